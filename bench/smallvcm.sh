#!/usr/bin/env bash
# Ours side by side with SmallVCM's path tracer (`smallvcm -a pt`) on its Cornell scenes
# (bench/README.md, "SmallVCM side by side"). SmallVCM is not part of this repository:
# build it elsewhere and pass its binary.
#
#   SMALLVCM=/path/to/smallvcm bash bench/smallvcm.sh      (or: make bench-smallvcm SMALLVCM=...)
#
# Settings (environment):
#   SMALLVCM    its binary (required)
#   THREADS     thread counts to measure, default "1 2"; each run is pinned with taskset
#               to CPUs 0..T-1 (SmallVCM takes its thread count from the CPUs it may use)
#   ITERATIONS  SmallVCM's iterations (-i) = our samples per pixel, default 16
#   SCENES      "ID:NAME ...", SmallVCM's -s id and our built-in, default the four ids of
#               its command line: 0 cornell-sun, 1 cornell-mirror-area, 2 cornell-point,
#               3 cornell-background (its masks 1 = cornell-area-diffuse and 449 =
#               cornell-area-spheres are not selectable there; a build that adds them as
#               ids 4 and 5 can pass "4:cornell-area-diffuse 5:cornell-area-spheres")
#   REF_SPP     samples per pixel of each of the two halves of a reference, default 128
#   VERIFY      1 (default): also render ours at the samples predicted to reach
#               SmallVCM's error and report the time and error measured; 0: skip
#   RENDER, COMPARE   our binaries, default build/render, build/bench/smallvcm_compare
#   OUT         work folder, default out/smallvcm (references cached in OUT/ref)
#
# Both sides render 512x512 (SmallVCM's only size), one camera path per pixel per
# iteration, and are timed by the wall clock of the whole process, back to back.
# Path length 10 (SmallVCM's default) = our --max-depth 10, with --min-depth 0 --sampler
# independent for SmallVCM's estimator (its roulette, plain random numbers). The errors are RMSEs against
# a reference of ours made of two independent halves, its own noise subtracted
# (build/bench/smallvcm_compare rmse): SmallVCM and `--max-depth 10` against the
# length-10 reference, our default (unbiased, no length limit) against the unlimited one.
set -euo pipefail

die() { echo "smallvcm.sh: $*" >&2; exit 2; }

[ -n "${SMALLVCM:-}" ] || die "set SMALLVCM to SmallVCM's binary (see bench/README.md, \"SmallVCM side by side\")"
[ -x "$SMALLVCM" ] || die "SMALLVCM=$SMALLVCM is not an executable file"
SMALLVCM=$(realpath "$SMALLVCM")
RENDER=$(realpath "${RENDER:-build/render}")
COMPARE=$(realpath "${COMPARE:-build/bench/smallvcm_compare}")
[ -x "$RENDER" ] || die "$RENDER not built (make)"
[ -x "$COMPARE" ] || die "$COMPARE not built (make build/bench/smallvcm_compare)"
command -v taskset >/dev/null || die "taskset is missing (Debian package util-linux)"
THREADS=${THREADS:-1 2}
ITERATIONS=${ITERATIONS:-16}
SCENES=${SCENES:-0:cornell-sun 1:cornell-mirror-area 2:cornell-point 3:cornell-background}
REF_SPP=${REF_SPP:-128}
VERIFY=${VERIFY:-1}
OUT=${OUT:-out/smallvcm}
readonly PIXELS=$((512 * 512)) MAX_PATH=10
# Ours as SmallVCM's estimator is (roulette with the reflectance from the first hit, plain
# random numbers), so that a path costs the same work on both sides; our defaults start
# roulette at the third hit and draw Sobol points, longer and dearer paths of less noise.
readonly AS_SMALLVCM=(--max-depth "$MAX_PATH" --min-depth 0 --sampler independent)
mkdir -p "$OUT/ref"
OUT=$(realpath "$OUT")

# timed LOG CPUS COMMAND...: runs it pinned to CPUs 0..CPUS-1 and writes "wall cpu"
# (seconds; cpu = user + system) to LOG.time, its output to LOG.log.
timed() {
    local log=$1 cpus=$2
    shift 2
    /usr/bin/time -f "%e %U %S" -o "$log.time" taskset -c "0-$((cpus - 1))" "$@" >"$log.log" 2>&1 ||
        die "failed: $* (see $log.log)"
    awk '{ printf "%s %.3f\n", $1, $2 + $3 }' "$log.time" >"$log.t"
}
wallOf() { cut -d' ' -f1 "$1.t"; }
cpuOf() { cut -d' ' -f2 "$1.t"; }
rmseOf() { "$COMPARE" rmse "$1" "$2" "$3" | awk '{ print $2 }'; }
calc() { awk "BEGIN { printf \"$1\n\", $2 }"; }

# The references: two halves of REF_SPP each, on every CPU; kept between runs.
reference() {  # NAME KIND(10|inf) HALF(1|2) -> path
    local file="$OUT/ref/$1-$2-$REF_SPP-$3.pfm" depth=()
    [ "$2" = 10 ] && depth=(--max-depth "$MAX_PATH")
    if [ ! -f "$file" ]; then
        "$RENDER" "$1" "${depth[@]}" --spp "$REF_SPP" --seed $((1000 + $3)) --quiet -o "$file" 2>"$file.log" ||
            die "reference $file failed (see $file.log)"
    fi
    echo "$file"
}

echo "# SmallVCM -a pt against ours: 512x512, $ITERATIONS iterations (spp), path length $MAX_PATH"
echo "# SmallVCM: $SMALLVCM; ours: $RENDER; references: 2 x $REF_SPP spp of ours; $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo
verifyColumns=""
[ "$VERIFY" = 1 ] && verifyColumns=" ours spp run | its s | its RMSE |"
echo "| scene | threads | SmallVCM Mpaths/s | ours L10 Mpaths/s | ratio | per CPU s: SmallVCM | ours L10 | ratio | SmallVCM s | SmallVCM RMSE (L10) | ours L10 s to it | ratio | ours default s to it | ratio |$verifyColumns CPU use S/10/def |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|$([ "$VERIFY" = 1 ] && echo '---:|---:|---:|')---|"
agreement=()
for entry in $SCENES; do
    id=${entry%%:*} name=${entry#*:}
    ref10a=$(reference "$name" 10 1) ref10b=$(reference "$name" 10 2)
    refInfA=$(reference "$name" inf 1) refInfB=$(reference "$name" inf 2)
    for t in $THREADS; do
        base="$OUT/$name-t$t"
        # Back to back, so both see the same load.
        timed "$base-smallvcm" "$t" "$SMALLVCM" -s "$id" -a pt -i "$ITERATIONS" -o "$base-smallvcm.hdr"
        timed "$base-ours10" "$t" "$RENDER" "$name" "${AS_SMALLVCM[@]}" --spp "$ITERATIONS" --threads "$t" --seed 1 -o "$base-ours10.pfm"
        timed "$base-oursdef" "$t" "$RENDER" "$name" --spp "$ITERATIONS" --threads "$t" --seed 1 -o "$base-oursdef.pfm"
        grep -q "^Scene: " "$base-smallvcm.log" || die "$SMALLVCM printed no scene for -s $id (see $base-smallvcm.log)"
        tS=$(wallOf "$base-smallvcm") t10=$(wallOf "$base-ours10") tDef=$(wallOf "$base-oursdef")
        eS=$(rmseOf "$base-smallvcm.hdr" "$ref10a" "$ref10b")
        e10=$(rmseOf "$base-ours10.pfm" "$ref10a" "$ref10b")
        eDef=$(rmseOf "$base-oursdef.pfm" "$refInfA" "$refInfB")
        # Unbiased Monte Carlo: the squared error falls as 1/samples, so reaching eS takes
        # (e / eS)^2 times the samples and, the setup being negligible, the time.
        need10=$(calc "%.4f" "$t10 * ($e10 / $eS)^2") needDef=$(calc "%.4f" "$tDef * ($eDef / $eS)^2")
        mS=$(calc "%.3f" "$ITERATIONS * $PIXELS / $tS / 1e6") m10=$(calc "%.3f" "$ITERATIONS * $PIXELS / $t10 / 1e6")
        cS=$(calc "%.3f" "$ITERATIONS * $PIXELS / $(cpuOf "$base-smallvcm") / 1e6")
        c10=$(calc "%.3f" "$ITERATIONS * $PIXELS / $(cpuOf "$base-ours10") / 1e6")
        use=$(calc "%.2f %.2f %.2f" "$(cpuOf "$base-smallvcm") / ($tS * $t), $(cpuOf "$base-ours10") / ($t10 * $t), $(cpuOf "$base-oursdef") / ($tDef * $t)")
        verify=""
        if [ "$VERIFY" = 1 ]; then
            spp=$(calc "%d" "int($ITERATIONS * ($eDef / $eS)^2 + 0.999)")
            [ "$spp" -ge 1 ] || spp=1
            timed "$base-oursver" "$t" "$RENDER" "$name" --spp "$spp" --threads "$t" --seed 1 -o "$base-oursver.pfm"
            verify=" $spp | $(wallOf "$base-oursver") | $(rmseOf "$base-oursver.pfm" "$refInfA" "$refInfB") |"
        fi
        echo "| $name (-s $id) | $t | $mS | $m10 | $(calc "%.2f" "$m10 / $mS") | $cS | $c10 | $(calc "%.2f" "$c10 / $cS") | $tS | $eS | $need10 | $(calc "%.3f" "$need10 / $tS") | $needDef | $(calc "%.3f" "$needDef / $tS") |$verify ${use// / / } |"
        last="$base"
    done
    # Image agreement: SmallVCM's last image (ITERATIONS iterations) against the length-10
    # reference, SmallVCM's noise taken as ours at its sample count (--ratio).
    agreement+=("$name: $("$COMPARE" agree "$last-smallvcm.hdr" "$ref10a" "$ref10b" --ratio "$(calc "%g" "$REF_SPP / $ITERATIONS")" | tr '\n' ';')")
done
echo
echo "Columns: Mpaths/s = iterations x 512^2 / wall seconds of the process; ratio = ours / SmallVCM;"
echo "per CPU s: the same per CPU second of the process (user + system; on a loaded machine the fairer"
echo "figure on 1 thread; on more it counts the threads' waiting too)."
echo "\"s to it\": the seconds ours needs for SmallVCM's RMSE, from its own RMSE at $ITERATIONS spp"
echo "(L10: ${AS_SMALLVCM[*]}, SmallVCM's estimator, against the length-$MAX_PATH reference; default: no limit, against the unlimited"
echo "reference); ratio = that / SmallVCM's seconds (goal: at most 0.2)."
[ "$VERIFY" = 1 ] && echo "Verification: ours default rendered at the predicted spp (rounded up): its seconds and RMSE."
echo "CPU use = CPU seconds / (wall seconds x threads): below about 0.9 the run shared its cores."
echo
echo "Image agreement, SmallVCM ($ITERATIONS iterations, last thread count) against ours at --max-depth $MAX_PATH"
echo "(mean z and 16x16 blocks: expect |z| < 3, mean_z2 near 1, median_abs_z near 0.674):"
for line in "${agreement[@]}"; do echo "- $line"; done
