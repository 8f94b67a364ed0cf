#!/usr/bin/env bash
# Specialised against generic path-tracing kernels (render --kernel auto|generic), side
# by side: for every built-in scene, ROUNDS interleaved runs of each on one thread, the
# median paths/s of each, their ratio, and whether the two images are bit-identical.
# usage: bench/kernel_ratios.sh RENDER [INTEGRATOR] [SPP] [ROUNDS]   (bench/README.md)
set -eu
render=$1
integrator=${2:-pt-mis}
spp=${3:-32}
rounds=${4:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
pps() { sed -n 's/.*"paths_per_second": \([0-9.]*\).*/\1/p' "$1"; }
echo "| scene | kernel | generic paths/s | specialised paths/s | ratio | identical |"
echo "|---|---|---|---|---|---|"
for scene in $("$render" --list-scenes | awk 'NR > 1 {print $1}'); do
    : >"$work/auto.txt"
    : >"$work/generic.txt"
    for _ in $(seq "$rounds"); do
        for kernel in auto generic; do
            "$render" "$scene" --integrator "$integrator" --kernel "$kernel" --threads 1 --spp "$spp" \
                --width 128 --height 128 -o "$work/$kernel.pfm" --stats "$work/$kernel.json" --quiet 2>/dev/null
            pps "$work/$kernel.json" >>"$work/$kernel.txt"
        done
    done
    name=$(sed -n 's/.*"kernel": "\([^"]*\)".*/\1/p' "$work/auto.json")
    a=$(median <"$work/auto.txt")
    g=$(median <"$work/generic.txt")
    same=$(cmp -s "$work/auto.pfm" "$work/generic.pfm" && echo yes || echo NO)
    printf '| %s | %s | %.0f | %.0f | %.3f | %s |\n' "$scene" "$name" "$g" "$a" "$(echo "$a / $g" | bc -l)" "$same"
done
