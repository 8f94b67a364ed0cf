#!/usr/bin/env bash
# Runs every fuzz target (FUZZ_BUILD/fuzz_*, built by `make fuzz`) for SECONDS each.
#   usage: tests/fuzz/run.sh FUZZ_BUILD SECONDS [RUNS]
# With RUNS (make test's smoke run), each target tries RUNS inputs from the seeds alone with
# a fixed random seed, so a given build finds the same things on every machine: a finding
# in CI is a finding here.
# Seeds: tests/bad/ and scenes/ (glTF files among them), a scene's mesh and a mesh's material library
# appended as in fuzz_input.h, two small films, a render --bench result and the images
# of scenes/textures/. What a run finds new is kept in
# FUZZ_BUILD/corpus/TARGET for the next run. A finding (crash, sanitizer report,
# exception other than InputError, an input over 10 s or 2 GB) fails the run; its
# input is saved in FUZZ_BUILD/findings/ (replay: FUZZ_BUILD/fuzz_TARGET FILE).
set -euo pipefail
build=$1
seconds=$2
runs=${3:-}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
seeds=$build/seeds
rm -rf "$seeds"
mkdir -p "$seeds/scene" "$seeds/obj" "$seeds/gltf" "$seeds/film" "$seeds/bench_json" "$seeds/texture" "$build/findings"

cut=$'\n#8<\n'

# An OBJ seed: the mesh, then its material library (if it names one that exists) as mesh.mtl.
obj_seed() {
    local obj=$1 lib
    lib=$(sed -n 's/^mtllib[[:space:]]\{1,\}\([^[:space:]]*\).*/\1/p' "$obj" | head -n 1)
    if [ -n "$lib" ] && [ -f "$(dirname "$obj")/$lib" ]; then
        sed 's/^mtllib .*/mtllib mesh.mtl/' "$obj"
        printf '%s' "$cut"
        cat "$(dirname "$obj")/$lib"
    else
        cat "$obj"
    fi
}

# A scene seed: the scene, then the first mesh it names (if that exists) as mesh.obj.
scene_seed() {
    local scene=$1 mesh
    mesh=$(sed -n 's/^mesh[[:space:]]\{1,\}\([^[:space:]]*\).*/\1/p' "$scene" | head -n 1)
    if [ -n "$mesh" ] && [ -f "$(dirname "$scene")/$mesh" ]; then
        sed 's/^mesh [^[:space:]]*/mesh mesh.obj/' "$scene"
        printf '%s' "$cut"
        obj_seed "$(dirname "$scene")/$mesh"
    else
        cat "$scene"
    fi
}

# A 2x1 film holding the sample ranges given.
film_seed() {
    {
        printf 'rt-film 1\nsize 2 1\nfingerprint 00000000deadbeef\nsamples %s\ndata\n' "$2"
        for _ in 1 2 3 4 5 6; do printf '\000\000\000\001\000\000\000\000'; done
        printf '\004\000\000\000\004\000\000\000'
    } >"$seeds/film/$1"
}

for f in "$root"/tests/bad/*.obj "$root"/scenes/meshes/*.obj; do obj_seed "$f" >"$seeds/obj/$(basename "$f")"; done
for f in "$root"/tests/bad/*.scene "$root"/scenes/*.scene; do scene_seed "$f" >"$seeds/scene/$(basename "$f")"; done
cp "$root"/tests/bad/*.gltf "$root"/tests/bad/*.glb "$root"/scenes/*.gltf "$seeds/gltf/"
film_seed whole.film "0 4"
film_seed ranges.film "0 2 6 8"
cp "$here/bench.json" "$seeds/bench_json/"
cp "$root"/scenes/textures/*.png "$seeds/texture/"

status=0
for source in "$here"/fuzz_*.cpp; do
    target=$(basename "$source" .cpp)
    target=${target#fuzz_}
    corpus=$build/corpus/$target
    limits=(-max_total_time="$seconds")
    if [ -n "$runs" ]; then
        corpus=$build/smoke-corpus/$target
        rm -rf "$corpus"
        limits+=(-runs="$runs" -seed=1)
    fi
    log=$build/findings/$target.log
    mkdir -p "$corpus"
    if "$build/fuzz_$target" "$corpus" "$seeds/$target" -dict="$here/$target.dict" "${limits[@]}" \
        -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/findings/$target-" \
        >"$log" 2>&1; then
        tried=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
        echo "fuzz $target: $tried inputs, no findings (corpus $(ls "$corpus" | wc -l) files)"
    else
        tail -n 40 "$log"
        echo "fuzz $target: FINDING: input in $build/findings/, log $log"
        status=1
    fi
done
exit $status
