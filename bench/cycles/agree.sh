#!/usr/bin/env bash
# make bench-cycles-agree (bench/README.md, "Cycles side by side: textures and
# environment"): does Cycles render SCENE as ours does? Two independent Cycles images
# (seeds 0 and 1, SPP samples each, through run.sh and cycles_render.py) against two of
# ours (seeds 1 and 2, SPP each), compared by smallvcm_compare agree --other-b: the mean
# of each channel with its z-score, and the z-scores of the BLOCKxBLOCK block means
# against the noise of both renderers, estimated from each one's pair.
#
#   bash bench/cycles/agree.sh SCENE SPP THREADS OUT [BLOCK]
# RENDER, COMPARE: our binaries (default build/render, build/bench/smallvcm_compare).
set -u
if [ $# -lt 4 ] || [ $# -gt 5 ]; then echo "usage: bench/cycles/agree.sh SCENE SPP THREADS OUT [BLOCK]" >&2; exit 2; fi
scene=$1 spp=$2 threads=$3 out=$4 block=${5:-16}
here=$(dirname "$0")
render=${RENDER:-build/render} compare=${COMPARE:-build/bench/smallvcm_compare}
for tool in "$render" "$compare"; do [ -x "$tool" ] || { echo "bench-cycles-agree: $tool is not built" >&2; exit 1; }; done
name=$(basename "$scene" .scene)
dir="$out/$name"
mkdir -p "$dir" || exit 1
# The film's size, which both renderers use (cycles_render.py reads it too; run.sh wants one).
size=$(awk '$1 == "film" { print $2 }' "$scene")
[ -n "$size" ] || { echo "bench-cycles-agree: $scene has no film line" >&2; exit 2; }
for seed in 0 1; do
    # --scale 0.1: the scenes' metres as Blender decimetres, so that Cycles samples the
    # lamp's triangles by area, as ours (its solid-angle sampling is darker; cycles_render.py
    # and bench/README.md say why the scale decides).
    # Sample offset 1: Cycles' sample 0 sits at every pixel's centre, a bias of about
    # 1/SPP where an edge crosses a pixel, which the noiseless sky's horizon shows.
    bash "$here/run.sh" "$scene" "$size" "$spp" "$threads" "$dir/cycles-seed$seed" 1 \
        --seed "$seed" --scale 0.1 --last-only --name "$name" || exit 1
done
for seed in 1 2; do
    "$render" "$scene" --spp "$spp" --seed "$seed" --threads "$threads" -o "$dir/ours-seed$seed.pfm" || exit 1
done
"$compare" agree "$dir/cycles-seed0/cycles-t$threads-spp$spp.pfm" "$dir/ours-seed1.pfm" "$dir/ours-seed2.pfm" \
    --other-b "$dir/cycles-seed1/cycles-t$threads-spp$spp.pfm" --block "$block" | tee "$dir/agree.txt"
