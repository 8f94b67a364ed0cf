#!/usr/bin/env bash
# The malformed-input corpus (tests/bad/) through the `render` command: every scene,
# OBJ and film file must exit 2 with one stderr line naming it (or the mesh or
# material library it includes, where the error is), write nothing, and neither
# crash (status >= 128, sanitizer report) nor hang (10 s). The messages themselves
# are checked by tests/loader_bad_input_test.cpp.
set -u
render=$(realpath "$1")
corpus=$(cd "$(dirname "$0")/bad" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
pass=0
fail=0

for file in "$corpus"/*; do
    name=$(basename "$file")
    stem=${name%.*}
    case $name in
        *.mtl) continue ;;  # reached through the .obj of the same name
        *.film) args=(merge "$file" -o outdir/x.png) ;;
        *) args=("$file" -o outdir/x.png --quiet) ;;
    esac
    # The files an error may name: this one, its material library, the meshes it names.
    names=("$name" "$stem.mtl")
    meshes=$(sed -n 's/^\(mesh\|instance\)[[:space:]]\{1,\}\([^[:space:]]*\).*/\2/p' "$file")
    for mesh in $meshes; do [ -f "$corpus/$mesh" ] && names+=("$mesh"); done
    rm -rf outdir && mkdir outdir
    timeout 10 "$render" "${args[@]}" >stdout.txt 2>stderr.txt
    rc=$?
    problem=""
    if [ $rc -eq 124 ]; then problem="hung (killed after 10 s)"
    elif [ $rc -ge 128 ]; then problem="crashed (exit $rc)"
    elif grep -qE 'Sanitizer|runtime error' stderr.txt; then problem="sanitizer report"
    elif [ $rc -ne 2 ]; then problem="exit $rc, expected 2"
    elif [ "$(wc -l <stderr.txt)" -ne 1 ]; then problem="not one line on stderr"
    elif [ -n "$(ls -A outdir)" ]; then problem="wrote $(ls -A outdir)"
    else
        problem="stderr names none of ${names[*]}"
        for n in "${names[@]}"; do grep -qF -- "$n" stderr.txt && problem=""; done
    fi
    if [ -z "$problem" ]; then
        pass=$((pass + 1))
    else
        fail=$((fail + 1))
        echo "FAIL: $name: $problem: $(head -c 2000 stderr.txt)"
    fi
done

echo "cli corpus: $pass passed, $fail failed"
[ $fail -eq 0 ]
