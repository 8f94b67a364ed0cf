#!/usr/bin/env bash
# make test-cross, one target: its unit tests and the benchmark's checksums under qemu-user,
# against this machine's build (issue 15: the same bits on every target).
#   bash tests/cross_test.sh NATIVE_RENDER TARGET_BUILD EMULATOR...
# e.g. bash tests/cross_test.sh build/render build-armhf qemu-arm -L /usr/arm-linux-gnueabihf
# The target is built with the serial backend (SERIAL=1): qemu-user hangs on a second
# thread on these machines, so nothing here may start one. Every run has a timeout, so a
# hang fails instead of blocking CI. Fails when a unit test fails, or when any of the 15
# checksums of `render --bench --bench-scale 0.001 --threads 1` differs from the native
# build's (compared with the native build of the same tree, not with a list: a change that
# moves every target's checksums alike is not this test's business).
set -euo pipefail
native=$1 build=$2
shift 2
emulator=("$@")
name=$(basename "$build")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The statistical tests that take half a minute or more under emulation (estimators
# agreeing, chi-square, ulp sweeps, a loader's speed) and check no bits: they run natively
# in make test, and the target's arithmetic is pinned down far more sharply by the bit
# tests, which all run here (films, checksums, kernels, thread counts, resume, shards).
# A renamed test just runs again.
slow='closed icosphere: rays from inside never escape,bsdf: sample() matches pdf()*,ztest on renders: *'
slow+=',flog is within 2 ulps*,BVH matches brute force on random soups,light tree: renders of many lights*'
slow+=',light tree: picks follow the probabilities*,methods: pt-uniform agrees with pt-mis'
slow+=',roulette and light-selection variants agree*,radiosity converges toward pt-mis*'
slow+=',solid-angle light sampling: the image of area sampling*,bad input: a million-vertex face*'
slow+=',estimator consistency: BSDF-only*'
slow+=',microfacet: sample() matches pdf()*,microfacet: white furnace*,rough materials: BSDF-only*'

echo "test-cross: $name: unit tests under ${emulator[0]} (all but the slow statistical ones)"
if ! timeout --kill-after=10 2400 "${emulator[@]}" "$build/unit_tests" --test-case-exclude="$slow" > "$tmp/unit.log" 2>&1; then
    tail -n 40 "$tmp/unit.log"
    echo "test-cross: $name: unit tests FAILED (or ran past 2400 s)"
    exit 1
fi
grep -E '^\[doctest\] (test cases|assertions)' "$tmp/unit.log"

# "scene | triangles or integrator | layout or sampler | kind or size | checksum", one line a
# benchmark row, from the Markdown tables on stdout.
checksums() {
    local label=$1
    shift
    if ! timeout --kill-after=10 900 "$@" --bench --bench-scale 0.001 --threads 1 --results "$tmp/$label" \
        > "$tmp/$label.log" 2>&1; then
        cat "$tmp/$label.log"
        echo "test-cross: $name: the $label benchmark FAILED (or ran past 900 s)"
        exit 1
    fi
    awk -F'|' 'NF > 2 && $(NF-1) ~ /^ [0-9a-f]+ $/ && length($(NF-1)) == 18 {print $2 "|" $3 "|" $4 "|" $5 "|" $(NF-1)}' "$tmp/$label.log"
}
checksums native "$native" > "$tmp/native.txt"
checksums "$name" "${emulator[@]}" "$build/render" > "$tmp/target.txt"
rows=$(wc -l < "$tmp/native.txt")
if [ "$rows" -eq 0 ] || ! diff "$tmp/native.txt" "$tmp/target.txt"; then
    echo "test-cross: $name: benchmark checksums differ from the native build's (< native, > $name; $rows rows)"
    exit 1
fi
echo "test-cross: $name: the $rows benchmark checksums equal the native build's"
