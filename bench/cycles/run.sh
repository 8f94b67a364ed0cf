#!/usr/bin/env bash
# The Blender half of make bench-cycles: renders SCENE with Cycles at spp 1, 2, 4, ...,
# SPP on each of THREADS (a comma list), one Blender process per thread count, and
# writes OUT/cycles.csv (bench/converge --peer reads it) with the PFMs beside it.
# Blender's start-up and scene export are not in the seconds: cycles_render.py takes
# Cycles' own render time from its log (--debug-cycles).
#
# SAMPLE_OFFSET (default 0) skips Cycles' first samples: 1 leaves out sample 0, which
# Cycles puts at every pixel's centre (bench/README.md, "Cycles side by side"). Words
# after it go to cycles_render.py as they are (bench/cycles/agree.sh: --seed, --scale,
# --last-only).
#
#   bash bench/cycles/run.sh SCENE SIZE SPP THREADS OUT [SAMPLE_OFFSET [CYCLES_RENDER_OPTION...]]
set -u
if [ $# -lt 5 ]; then echo "usage: bench/cycles/run.sh SCENE SIZE SPP THREADS OUT [SAMPLE_OFFSET [CYCLES_RENDER_OPTION...]]" >&2; exit 2; fi
scene=$1 size=$2 spp=$3 threads=$4 out=$5 offset=${6:-0}
shift $(($# < 6 ? $# : 6))
here=$(dirname "$0")
command -v blender >/dev/null 2>&1 || { echo "bench-cycles: blender is not installed (sudo apt-get install -y blender)" >&2; exit 1; }
mkdir -p "$out" || exit 1
rm -f "$out"/cycles-t*-spp*.pfm "$out"/cycles-t*.csv
echo "scene,method,threads,spp,seconds,image" >"$out/cycles.csv.tmp"
for t in ${threads//,/ }; do
    log="$out/blender-t$t.log"
    blender -b --factory-startup -noaudio --debug-cycles --python-exit-code 2 -t "$t" \
        -P "$here/cycles_render.py" -- --scene "$scene" --spp "$spp" --threads "$t" --size "$size" --out "$out" \
        --sample-offset "$offset" "$@" \
        >"$log" 2>&1
    rc=$?
    grep '^cycles_render:' "$log" >&2
    if [ $rc -ne 0 ] || [ ! -f "$out/cycles-t$t.csv" ]; then
        echo "bench-cycles: Blender failed (exit $rc), see $log" >&2
        exit 1
    fi
    tail -n +2 "$out/cycles-t$t.csv" >>"$out/cycles.csv.tmp"
done
mv "$out/cycles.csv.tmp" "$out/cycles.csv"
echo "bench-cycles: wrote $out/cycles.csv" >&2
