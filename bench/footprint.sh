#!/usr/bin/env bash
# The footprint table of README.md, in Markdown on stdout. `make footprint` builds both
# binaries and runs this:
#     bench/footprint.sh FULL_RENDER SMALLEST_RENDER MESH.obj
# SMALLEST_RENDER: the build with no optional kernel feature (make KERNEL_FEATURES=0).
# Memory comes from render --stats: the peak resident set (getrusage, taken after the
# outputs are written) and the bytes of the film and the scene by category.
set -euo pipefail
full=$1 smallest=$2 mesh=$3
for f in "$full" "$smallest" "$mesh"; do
    [ -f "$f" ] || { echo "footprint: $f: no such file" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# render ARGS...: runs the full build with --stats into $work/stats.json, stderr kept for a failure.
render() {
    "$full" "$@" --quiet --stats "$work/stats.json" 2>"$work/stderr" ||
        { echo "footprint: render $*: $(cat "$work/stderr")" >&2; exit 1; }
}
# member KEY: an integer member of that --stats JSON (the memory figures are unique keys).
member() { sed -n "s/.*\"$1\": \([0-9][0-9]*\)[,}].*/\1/p" "$work/stats.json" | head -1; }
grouped() { echo "$1" | sed ':a;s/\B[0-9]\{3\}\>/,&/;ta'; }
mib() { awk -v b="$1" 'BEGIN { printf "%.1f MiB", b / 1048576 }'; }
per() { awk -v b="$1" -v n="$2" 'BEGIN { printf "%.1f", b / n }'; }
binary() {
    strip -o "$work/stripped" "$1"
    echo "$(grouped "$(stat -c %s "$1")") / $(grouped "$(stat -c %s "$work/stripped")") / $(grouped "$(size "$1" | awk 'NR == 2 { print $1 }')")"
}

size=512 spp=16
render cornell --width $size --height $size --spp $spp -o "$work/cornell.png"
cornell_peak=$(member peak_resident_bytes) film=$(member film)
threads=$(member threads)
render "$mesh" --width 64 --height 64 --spp 1 -o "$work/mesh.pfm"
triangles=$(member triangles) geometry=$(member geometry) normals=$(member normals) bvh=$(member bvh)
mesh_peak=$(member peak_resident_bytes)

simd=$(sed -n 's/.*"simd": "\([a-z0-9]*\)".*/\1/p' "$work/stats.json")
echo "$(date -u +%Y-%m-%d), $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), SIMD $simd, $(${CXX:-g++} --version | head -1)"
echo
echo "| figure | value |"
echo "|---|---:|"
echo "| \`render\`, full build: file / stripped / code (text) bytes | $(binary "$full") |"
echo "| \`render\`, \`KERNEL_FEATURES=0\` (1 kernel of 24): file / stripped / code bytes | $(binary "$smallest") |"
echo "| peak memory, \`render cornell --width $size --height $size --spp $spp\` ($threads threads, PNG) | $(mib "$cornell_peak") |"
echo "| film (fixed-point sums and a count) | $(per "$film" $((size * size))) bytes a pixel |"
echo "| $(basename "$mesh") ($(grouped "$triangles") triangles): geometry + normals | $(per $((geometry + normals)) "$triangles") bytes a triangle |"
echo "| $(basename "$mesh"): BVH | $(per "$bvh" "$triangles") bytes a triangle |"
echo "| $(basename "$mesh"): peak memory (64x64, 1 spp) | $(mib "$mesh_peak") |"
