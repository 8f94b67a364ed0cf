#!/usr/bin/env bash
# Instancing, measured (bench/README.md, "Instancing"): peak memory of one mesh against
# a 10x10 grid of its instances, and render time of N instances against the same N
# copies flattened with `mesh` lines (the same transforms), on 1 thread, runs
# interleaved, user CPU seconds. Markdown on stdout.
#     bench/instances.sh RENDER MESH.obj [N (16)] [REPEATS (3)]
# The scenes are written to a scratch folder with a copy of MESH: a floor, a ceiling
# lamp and the meshes on a grid, every third one red, each turned and scaled a little.
set -euo pipefail
render=$(realpath "$1") mesh=$2 n=${3:-16} repeats=${4:-3}
[ -f "$mesh" ] || { echo "instances: $mesh: no such file" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$mesh" "$work/mesh.obj"

# scene NAME KEYWORD COUNT: the grid scene with COUNT `KEYWORD mesh.obj` lines.
scene() {
    {
        echo "camera eye 6 5 -7 target 6 0 6 fov 50"
        echo "film 256 256"
        echo "material floor kd 0.6"
        echo "material lamp ke 8"
        echo "material red kd 0.7 0.2 0.2"
        echo "quad -2 -0.5 -2  -2 -0.5 14  14 -0.5 14  14 -0.5 -2 floor"
        echo "quad 2 8 2  10 8 2  10 8 10  2 8 10 lamp"
        for ((i = 0; i < $3; i++)); do
            material=""
            [ $((i % 3)) -eq 0 ] && material=" material red"
            awk -v i=$i -v k="$2" -v m="$material" 'BEGIN {
                printf "%s mesh.obj%s scale %.2f rotate 0 1 0 %d translate %.1f 0 %.1f\n",
                       k, m, 1 + 0.05 * (i % 4), i * 37 % 360, (i % 10) * 1.3, int(i / 10) * 1.3 }'
        done
    } >"$work/$1.scene"
}

# run NAME ARGS...: renders NAME.scene with --stats into NAME.json; prints user CPU seconds.
run() {
    local name=$1
    shift
    /usr/bin/time -f %U -o "$work/time" "$render" "$work/$name.scene" -o "$work/$name.png" --quiet \
        --stats "$work/$name.json" "$@" 2>"$work/stderr" ||
        { echo "instances: render $name: $(cat "$work/stderr")" >&2; exit 1; }
    cat "$work/time"
}
member() { sed -n "s/.*\"$2\": \([0-9.][0-9.]*\).*/\1/p" "$work/$1.json" | head -1; }
mib() { awk -v b="$1" 'BEGIN { printf "%.1f MiB", b / 1048576 }'; }

scene one mesh 1
scene grid instance 100
scene instanced instance "$n"
scene flattened mesh "$n"
echo "$(date -u +%Y-%m-%d), $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(basename "$mesh")"
echo
echo "| scene | triangles | peak memory | BVH bytes | scene bytes (geometry + normals) |"
echo "|---|---:|---:|---:|---:|"
for name in one grid; do
    run $name --spp 1 >/dev/null
    triangles=$(($(member $name triangles) + $(member $name instanced_triangles)))
    echo "| $name | $triangles | $(mib "$(member $name peak_resident_bytes)") | $(mib "$(member $name bvh)") |" \
        "$(mib $(($(member $name geometry) + $(member $name normals)))) |"
done
echo
echo "| $n meshes, 256x256, 16 spp, 1 thread | user s (best of $repeats) | render s (best) | BVH build s |"
echo "|---|---:|---:|---:|"
declare -A user=() seconds=()
for ((r = 0; r < repeats; r++)); do
    for name in instanced flattened; do
        u=$(run $name --spp 16 --threads 1)
        s=$(member $name seconds)
        if [ -z "${user[$name]:-}" ] || awk -v a="$u" -v b="${user[$name]}" 'BEGIN { exit !(a < b) }'; then
            user[$name]=$u
        fi
        if [ -z "${seconds[$name]:-}" ] || awk -v a="$s" -v b="${seconds[$name]}" 'BEGIN { exit !(a < b) }'; then
            seconds[$name]=$s
        fi
    done
done
for name in instanced flattened; do
    printf "| %s | %.2f | %.2f | %.3f |\n" $name "${user[$name]}" "${seconds[$name]}" "$(member $name build_seconds)"
done
