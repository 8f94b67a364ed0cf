#!/usr/bin/env bash
# Command-line contract of `render`: outputs, exit codes, one-line errors that name
# the file and line, and no file written on failure.
set -u
render=$(realpath "$1")
render_mpi=${2:+$(realpath "$2")}  # resolved before the cd below
scenes=$(realpath "$(dirname "$0")/../scenes")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
pass=0
fail=0

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
# field NAME < JSON: the value of "NAME" (a number or a string without commas).
field() { sed -n "s/.*\"$1\": \"*\([^,\"]*\)\"*,.*/\1/p"; }

# expect_error NAME EXPECTED_SUBSTRING ARGS...: exit 2, message on stderr, no image.
expect_error() {
    local name=$1 want=$2
    shift 2
    rm -rf outdir && mkdir outdir
    "$render" "$@" -o outdir/x.png --quiet >stdout.txt 2>stderr.txt
    local rc=$?
    if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2 ($(cat stderr.txt))"; return; fi
    if ! grep -qF -- "$want" stderr.txt; then bad "$name: stderr lacks '$want': $(cat stderr.txt)"; return; fi
    if [ "$(wc -l <stderr.txt)" -ne 1 ]; then bad "$name: not one line: $(cat stderr.txt)"; return; fi
    if [ -n "$(ls -A outdir)" ]; then bad "$name: wrote $(ls -A outdir)"; return; fi
    ok
}

# --- errors ------------------------------------------------------------------
expect_error "unknown flag" "unknown option '--bogus'" cornell --bogus
expect_error "unknown built-in" "unknown scene 'nosuchscene'" nosuchscene
expect_error "missing file" "missing.scene" missing.scene
expect_error "bad spp" "--spp: 'abc' is not an integer" cornell --spp abc
expect_error "zero spp" "--spp: 0 is out of range" cornell --spp 0
expect_error "unknown integrator" "unknown integrator 'nope'" cornell --integrator nope
expect_error "spp and time" "exclude each other" cornell --spp 4 --time 1
RT_BVH_LAYOUT=octree expect_error "bad RT_BVH_LAYOUT" "RT_BVH_LAYOUT=octree: not one of binary, float, quantized" cornell --spp 1

printf 'material white kd 0.5 0.5 0.5\nsphere 0 0 0 1 white\nbogus 1 2 3\n' >bad-keyword.scene
expect_error "malformed scene line" "bad-keyword.scene:3:" bad-keyword.scene
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n' >bad-index.obj
expect_error "OBJ index out of range" "bad-index.obj:4:" bad-index.obj
printf 'v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n' >nan.obj
expect_error "non-finite coordinate" "nan.obj:2:" nan.obj
mkdir -p adir.scene
expect_error "directory as scene" "adir.scene" adir.scene
printf 'PF\n4 2\n-1.0\nshort' >cut.pfm
printf 'environment cut.pfm\nmaterial m kd 0.5 0.5 0.5\nsphere 0 0 3 1 m\n' >env.scene
expect_error "truncated environment map" "cut.pfm: PFM data is shorter than its header says" env.scene
expect_error "bad environment sampling" "--environment-sampling: 'cosine' is not importance or uniform" cornell --environment-sampling cosine

rm -rf outdir && mkdir outdir
"$render" cornell --spp 1 --width 8 --height 8 -o no/such/dir/x.png --quiet 2>stderr.txt
rc=$?
if [ $rc -eq 2 ] && grep -qF "no/such/dir/x.png" stderr.txt; then ok; else bad "unwritable output: rc $rc $(cat stderr.txt)"; fi
"$render" cornell --spp 1 --width 8 --height 8 -o outdir/x.tiff --quiet 2>stderr.txt
rc=$?
if [ $rc -eq 2 ] && grep -qF "x.tiff" stderr.txt && [ -z "$(ls -A outdir)" ]; then ok; else bad "unknown format: rc $rc"; fi

# --- success -----------------------------------------------------------------
"$render" cornell-area-spheres --spp 2 --width 24 --height 16 -o a.png -o a.ppm -o a.pfm \
    --stats a.json --quiet 2>stderr.txt
rc=$?
if [ $rc -eq 0 ] && [ -s a.png ] && [ -s a.ppm ] && [ -s a.pfm ] && [ -s a.json ]; then ok; else bad "render: rc $rc $(cat stderr.txt)"; fi
if grep -q "24x16, 2 spp" stderr.txt && grep -q "NaN/Inf dropped 0" stderr.txt; then ok; else bad "summary line: $(cat stderr.txt)"; fi
if [ "$(head -c 3 a.pfm | od -An -c | tr -d ' ')" = 'PF\n' ]; then ok; else bad "PFM header"; fi
# --explain names the kernel and what this scene leaves out, renders nothing; the stats
# JSON says the same; --kernel generic gives the specialised kernel's image.
"$render" cornell --explain -o explained.png >explain.txt 2>stderr.txt
if [ $? -eq 0 ] && [ ! -e explained.png ] && grep -q "kernel: diffuse+area-lights" explain.txt &&
    grep -q "Phong, mirror and glass lobes" explain.txt && grep -q "sphere arrays" explain.txt &&
    ! grep -q "light-selection table" explain.txt; then ok; else bad "--explain cornell: $(cat explain.txt stderr.txt)"; fi
# The light selection: power on cornell (two triangles), the tree by default on many
# lights and on request anywhere; the stats JSON names it.
"$render" many-lights --explain >explain.txt 2>&1
if grep -q "light selection: tree (light tree of" explain.txt; then ok; else bad "--explain many-lights: $(cat explain.txt)"; fi
"$render" cornell --explain >explain.txt 2>&1
if grep -q "light selection: power" explain.txt; then ok; else bad "--explain cornell selection: $(cat explain.txt)"; fi
"$render" cornell --lights tree --spp 1 --width 8 --height 8 -o tree.png --stats tree.json --quiet 2>/dev/null
if grep -q '"light_selection": "tree", "light_tree_nodes": 3' tree.json; then ok; else bad "--lights tree stats: $(cat tree.json)"; fi
expect_error "--lights nearest" "--lights: 'nearest' is not auto, tree, power, uniform or all" cornell --lights nearest
"$render" cornell-sun --explain >explain.txt 2>&1
if grep -q "kernel: one-light" explain.txt && grep -q "light-selection table" explain.txt &&
    ! grep -q "sphere arrays" explain.txt && ! grep -q "Phong" explain.txt; then ok; else bad "--explain cornell-sun: $(cat explain.txt)"; fi
if grep -q '"kernel": "area-lights+smooth"' a.json && grep -q '"peak_resident_bytes": [1-9]' a.json &&
    grep -q '"what": "texture coordinates' a.json && ! grep -q '"what": "sphere arrays' a.json; then ok; else bad "stats JSON: kernel, memory, left_out"; fi
"$render" cornell-mirror-area --spp 2 --width 12 --height 12 -o auto.pfm --quiet 2>/dev/null
"$render" cornell-mirror-area --spp 2 --width 12 --height 12 --kernel generic -o generic.pfm --quiet 2>/dev/null
if cmp -s auto.pfm generic.pfm; then ok; else bad "--kernel generic changes the image"; fi
expect_error "bad kernel" "--kernel: 'fast' is not auto or generic" cornell --kernel fast
expect_error "bad triangle-lights" "--triangle-lights: 'sphere' is not adaptive, solid-angle or area" cornell --triangle-lights sphere
# Triangle lights by solid angle or by area: other noise (other bits), and a checkpoint of
# one is not resumed by the other.
"$render" cornell --spp 2 --width 12 --height 12 --triangle-lights solid-angle -o sa.pfm -o sa.film --quiet 2>/dev/null
"$render" cornell --spp 2 --width 12 --height 12 --triangle-lights area -o ar.pfm --quiet 2>/dev/null
if [ -s sa.pfm ] && [ -s ar.pfm ] && ! cmp -s sa.pfm ar.pfm; then ok; else bad "--triangle-lights solid-angle vs area: same image or none"; fi
"$render" cornell --spp 4 --width 12 --height 12 --triangle-lights area --resume sa.film -o r.pfm --quiet 2>stderr.txt
rc=$?
if [ $rc -eq 2 ] && grep -q "refusing to resume" stderr.txt; then ok; else bad "resume across --triangle-lights: rc $rc $(cat stderr.txt)"; fi
# An environment map (a PFM the renderer wrote above): --explain, the stats JSON, and a
# checkpoint with one environment sampling is not resumed with the other.
printf 'environment a.pfm scale 2 rotate 30\nmaterial m kd 0.5 0.5 0.5\nsphere 0 0 3 1 m\n' >sky.scene
"$render" sky.scene --explain >explain.txt 2>&1
if grep -q "lights (1): environment" explain.txt && ! grep -q "environment map and" explain.txt &&
    "$render" cornell --explain | grep -q "environment map and its sampling distribution: the scene has no environment map"
then ok; else bad "--explain with and without an environment: $(cat explain.txt)"; fi
"$render" sky.scene --spp 2 --width 12 --height 12 -o sky.film --stats sky.json --quiet 2>/dev/null
if grep -q '"environment": [1-9]' sky.json; then ok; else bad "stats JSON: environment bytes"; fi
"$render" sky.scene --spp 4 --width 12 --height 12 --environment-sampling uniform --resume sky.film -o r.pfm --quiet 2>stderr.txt
rc=$?
if [ $rc -eq 2 ] && grep -q "refusing to resume" stderr.txt; then ok; else bad "resume across --environment-sampling: rc $rc $(cat stderr.txt)"; fi
# Instances: --explain and the stats JSON count them (the emitting one flattened), a moved
# placement is another scene to a checkpoint, and radiosity refuses them in one line.
cp "$scenes/meshes/star-prism.obj" "$scenes/meshes/star-prism.mtl" .
inst() {
    printf 'camera eye 0 1 -4 target 0 0 2 fov 60\nmaterial white kd 0.5\nmaterial lamp ke 4\n'
    printf 'quad -3 3 0  3 3 0  3 3 5  -3 3 5 lamp\ninstance star-prism.obj translate %s 0 2\n' "$1"
    printf 'instance star-prism.obj material white scale -1.5 translate 1.5 0 2\n'
    printf 'instance star-prism.obj material lamp scale 0.5 translate -1.5 0 2\n'
}
inst 0 >inst.scene
inst 0.25 >moved.scene
"$render" inst.scene --explain >explain.txt 2>&1
if grep -q "instances: 2 placing 72 triangles" explain.txt && grep -q "1 emitting instances flattened" explain.txt
then ok; else bad "--explain with instances: $(cat explain.txt)"; fi
"$render" inst.scene --spp 2 --width 12 --height 12 -o inst.png -o inst.film --stats inst.json --quiet 2>stderr.txt
if [ -s inst.png ] && grep -q '"instances": 2, "instanced_triangles": 72, "instances_flattened": 1' inst.json
then ok; else bad "render with instances: $(cat stderr.txt) $(cat inst.json)"; fi
"$render" moved.scene --spp 4 --width 12 --height 12 --resume inst.film -o r.pfm --quiet 2>stderr.txt
rc=$?
if [ $rc -eq 2 ] && grep -q "refusing to resume" stderr.txt; then ok; else bad "resume a moved instance: rc $rc $(cat stderr.txt)"; fi
expect_error "radiosity with instances" "radiosity: the scene has instances" inst.scene --integrator radiosity
expect_error "stochastic radiosity with instances" "radiosity: the scene has instances" inst.scene \
    --integrator radiosity-stochastic
if grep -q '"spp": 2' a.json && grep -q '"nonfinite_dropped": 0' a.json; then ok; else bad "stats JSON"; fi
"$render" cornell --spp 1 --width 8 --height 8 --sampler independent --seed 7 -o s.png --stats s.json --quiet 2>/dev/null
if grep -q '"sampler": "independent"' s.json && grep -q '"seed": 7' s.json && grep -q '"sampler": "sobol"' a.json
then ok; else bad "stats JSON: sampler and seed"; fi
# The edge samples and the start-up's phases: four non-negative seconds, the total at least
# their sum.
if grep -q '"edge_samples": 16' a.json && sed -n 's/.*"startup_seconds": {"load": \([0-9.]*\), "bvh": \([0-9.]*\), "lights": \([0-9.]*\), "total": \([0-9.]*\)}.*/\1 \2 \3 \4/p' a.json |
    awk 'NF == 4 && $4 >= $1 + $2 + $3 - 1e-5 { found = 1 } END { exit !found }'
then ok; else bad "stats JSON: edge samples and start-up seconds: $(grep -E 'edge|startup' a.json)"; fi
if [ -z "$(ls -A | grep -i tmp)" ]; then ok; else bad "temporary files left: $(ls -A)"; fi

# Textures (scenes/textured.obj): --explain names the texture kernel, the stats JSON counts
# the images' bytes; 1 and 2 threads agree; a damaged image is an error naming the MTL
# line, a missing one a warning (the constant colour is used).
"$render" "$scenes/textured.obj" --explain >explain.txt 2>&1
if grep -q "kernel: diffuse+area-lights+textures" explain.txt && ! grep -q "texture coordinates" explain.txt
then ok; else bad "--explain textured.obj: $(cat explain.txt)"; fi
"$render" "$scenes/textured.obj" --spp 2 --width 24 --height 16 --threads 1 -o tex1.pfm --stats tex.json --quiet 2>stderr.txt
"$render" "$scenes/textured.obj" --spp 2 --width 24 --height 16 --threads 2 --tile 5 -o tex2.pfm --quiet 2>/dev/null
if [ -s tex1.pfm ] && cmp -s tex1.pfm tex2.pfm && grep -q '"textures": [1-9]' tex.json && ! grep -q warning stderr.txt
then ok; else bad "textured render: $(cat stderr.txt)"; fi
"$render" "$scenes/textured.obj" --integrator whitted --spp 1 --width 8 --height 8 -o w.png --quiet 2>stderr.txt
if grep -q "whitted: texture maps are ignored" stderr.txt; then ok; else bad "textures with whitted: $(cat stderr.txt)"; fi
mkdir -p tex && cp "$scenes/textured.obj" "$scenes/textured.mtl" tex/ && mkdir -p tex/textures &&
    cp "$scenes"/textures/*.png tex/textures/ && printf 'not a png' >tex/textures/checker.png
expect_error "damaged texture" "textured.mtl:5: map_Kd: " tex/textured.obj --spp 1 --width 8 --height 8
rm tex/textures/checker.png
"$render" tex/textured.obj --spp 1 --width 8 --height 8 -o missing.png --quiet 2>stderr.txt
rc=$?
if [ $rc -eq 0 ] && [ -s missing.png ] && grep -q "textured.mtl:5: map_Kd 'textures/checker.png' not found" stderr.txt
then ok; else bad "missing texture: rc $rc $(cat stderr.txt)"; fi

# glTF (scenes/gltf-boxes.gltf): its own camera, no warnings, 1 and 2 threads agree; a
# mesh line reads a glTF file.
"$render" "$scenes/gltf-boxes.gltf" --spp 1 --width 24 --height 16 --threads 1 -o g1.pfm --quiet 2>stderr.txt
"$render" "$scenes/gltf-boxes.gltf" --spp 1 --width 24 --height 16 --threads 2 --tile 5 -o g2.pfm --quiet 2>/dev/null
if [ -s g1.pfm ] && cmp -s g1.pfm g2.pfm && ! grep -q warning stderr.txt; then ok; else bad "glTF render: $(cat stderr.txt)"; fi
cp "$scenes/gltf-boxes.gltf" . && printf 'camera eye 0 1 5 target 0 0.5 0\nmesh gltf-boxes.gltf\n' >gltf-mesh.scene
"$render" gltf-mesh.scene --spp 1 --width 8 --height 8 -o gm.png --quiet 2>stderr.txt
if [ -s gm.png ] && ! grep -q warning stderr.txt; then ok; else bad "glTF mesh line: $(cat stderr.txt)"; fi

# make bench-cycles-agree's scenes (bench/README.md) load and render without a warning, on 1
# and 2 threads alike: the textured OBJ (colour, normal and alpha maps) and the glTF metals
# under an HDR environment.
for name in cycles-textured cycles-metal; do
    "$render" "$scenes/$name.scene" --spp 1 --width 16 --height 16 --threads 1 -o c1.pfm --quiet 2>stderr.txt
    "$render" "$scenes/$name.scene" --spp 1 --width 16 --height 16 --threads 2 --tile 5 -o c2.pfm --quiet 2>/dev/null
    if [ -s c1.pfm ] && cmp -s c1.pfm c2.pfm && ! grep -q warning stderr.txt; then ok; else bad "$name.scene: $(cat stderr.txt)"; fi
done

# Bit-identical for any thread count and tile size.
"$render" cornell-area-spheres --spp 3 --width 32 --height 32 --threads 1 -o t1.pfm --quiet 2>/dev/null
"$render" cornell-area-spheres --spp 3 --width 32 --height 32 --threads 2 --tile 5 -o t2.pfm --quiet 2>/dev/null
if cmp -s t1.pfm t2.pfm; then ok; else bad "1 vs 2 threads differ"; fi

# scenes/cornell-box.{scene,obj,mtl} are the built-in cornell as files (bench/cycles renders
# them with Blender): the same triangles, materials and camera give the same image bit for bit,
# through the scene file's camera and through the command line's.
"$render" cornell --spp 2 --width 48 --height 40 -o builtin.pfm --quiet 2>/dev/null
"$render" "$scenes/cornell-box.scene" --spp 2 --width 48 --height 40 -o boxfile.pfm --quiet 2>/dev/null
if cmp -s builtin.pfm boxfile.pfm; then ok; else bad "scenes/cornell-box.scene differs from the built-in cornell"; fi
"$render" "$scenes/cornell-box.obj" --eye 278,273,-800 --target 278,273,-799 --up 0,1,0 --fov 39.3076477 \
    --spp 2 --width 48 --height 40 -o boxobj.pfm --quiet 2>/dev/null
if cmp -s builtin.pfm boxobj.pfm; then ok; else bad "scenes/cornell-box.obj with the built-in's camera differs from cornell"; fi
# Rough materials (scenes/README.md): the kernel with GGX lobes; a smooth scene says it left
# them out; a method without them warns that it renders them smooth.
"$render" "$scenes/rough-spheres.scene" --explain >explain.txt 2>&1
if grep -q "BSDFs: diffuse, mirror, dielectric, microfacet;" explain.txt && grep -q "kernel: untextured" explain.txt &&
    ! grep -q "GGX" explain.txt; then ok; else bad "--explain rough-spheres: $(cat explain.txt)"; fi
"$render" cornell --explain >explain.txt 2>&1
if grep -q "GGX microfacet lobes (rough mirror, rough glass, metallic-roughness): no material is rough" explain.txt
then ok; else bad "--explain cornell, GGX: $(cat explain.txt)"; fi
"$render" "$scenes/rough-spheres.scene" --integrator whitted --spp 1 --width 8 --height 6 -o whitted.png 2>stderr.txt
if [ $? -eq 0 ] && grep -q "warning: GGX microfacet lobes: whitted renders a rough km as the smooth" stderr.txt
then ok; else bad "whitted on rough materials: $(cat stderr.txt)"; fi

# SIGINT stops at the next tile, writes the image so far and exits 130.
"$render" cornell --spp 100000 --width 64 --height 64 -o int.pfm --quiet 2>int.txt &
pid=$!
sleep 2
kill -INT $pid
wait $pid
rc=$?
if [ $rc -eq 130 ] && [ -s int.pfm ] && grep -q "stopped by signal 2" int.txt; then ok; else bad "SIGINT: rc $rc $(cat int.txt)"; fi

# Checkpoint on SIGINT, then --resume: bit-identical to an uninterrupted render.
args="cornell --width 48 --height 48 --quiet"
"$render" $args --spp 2000 -o whole.pfm 2>/dev/null
"$render" $args --spp 2000 -o cut.pfm --checkpoint cut.film --threads 1 --tile 64 2>/dev/null &
pid=$!
sleep 1
sleep 0.5
kill -TERM $pid
wait $pid
rc=$?
if [ $rc -eq 143 ] && [ -s cut.film ]; then ok; else bad "SIGTERM checkpoint: rc $rc"; fi
"$render" $args --spp 2000 --resume cut.film -o resumed.pfm 2>/dev/null
if cmp -s whole.pfm resumed.pfm; then ok; else bad "resumed render differs from the uninterrupted one"; fi
"$render" cornell-sun --width 48 --height 48 --spp 2000 --resume cut.film -o other.pfm --quiet 2>stderr.txt
if [ $? -eq 2 ] && grep -q "another scene or other settings" stderr.txt && [ ! -e other.pfm ]; then ok; else bad "foreign checkpoint accepted"; fi

# A stop within a pass (one pass of 1536 x 1536 at 1 spp takes seconds on one thread):
# obeyed at the next tile, the pass cut short named in the checkpoint ("partial 0 1"),
# which resumes to the uninterrupted image, and which merge adds to no other film.
big="cornell --width 1536 --height 1536 --spp 1 --tile 8 --quiet"
"$render" $big --threads 1 -o cutbig.ppm --checkpoint cutbig.film 2>cutbig.txt &
pid=$!
sleep 0.5
kill -TERM $pid
wait $pid
rc=$?
if [ $rc -eq 143 ] && grep -aq "^partial 0 1$" cutbig.film && grep -q "in part of the image" cutbig.txt; then ok
else bad "SIGTERM within a pass: rc $rc $(cat cutbig.txt)"; fi
"$render" $big -o wholebig.ppm 2>/dev/null
"$render" $big --resume cutbig.film -o resumedbig.ppm 2>/dev/null
if cmp -s wholebig.ppm resumedbig.ppm; then ok; else bad "resumed render of a pass cut short differs"; fi
"$render" merge cutbig.film cutbig.film -o mergedbig.ppm 2>stderr.txt
if [ $? -eq 2 ] && grep -q "stopped within a pass" stderr.txt && [ ! -e mergedbig.ppm ]; then ok
else bad "merge of a pass cut short: $(cat stderr.txt)"; fi

# Streamed renders (rows of tiles written as they finish) give the bytes of the
# whole-film render: PPM, PFM and PNG, sizes that are no multiple of the tile, paths
# of every length, and (1100 x 1000, emitters seen directly) two groups of bands of at
# least 2^20 pixels.
for opts in "--spp 3 --width 50 --height 170 --tile 8 --threads 1" "--spp 3 --width 50 --height 170 --threads 2" \
    "--spp 1 --max-depth 1 --width 1100 --height 1000 --threads 2"; do
    opts="cornell $opts --quiet"
    "$render" $opts --stream off -o sw.ppm -o sw.pfm -o sw.png --stats sw.json 2>/dev/null
    "$render" $opts --stream on -o ss.ppm -o ss.pfm -o ss.png --stats ss.json 2>stderr.txt
    for ext in ppm pfm png; do
        if [ -s ss.$ext ] && cmp -s sw.$ext ss.$ext; then ok; else bad "streamed .$ext differs ($opts)"; fi
    done
    if grep -q '"film_storage": "streamed"' ss.json && grep -q '"film_storage": "whole"' sw.json &&
        [ "$(field film_checksum <ss.json)" = "$(field film_checksum <sw.json)" ] && grep -q "film streamed" stderr.txt
    then ok; else bad "streamed stats ($opts): $(cat stderr.txt)"; fi
done
rm -f sw.* ss.*
"$render" cornell --width 16384 --height 16384 --spp 1 --explain >explain.txt 2>&1
if grep -q "^film: streamed in rows of tiles (the whole film would take 7168 MiB" explain.txt; then ok
else bad "--explain 16384^2: $(cat explain.txt)"; fi
"$render" cornell --width 16384 --height 16384 --spp 1 --checkpoint c.film --explain >explain.txt 2>&1
if grep -q "^film: whole (a checkpoint is the whole film)" explain.txt; then ok; else bad "--explain with --checkpoint: $(cat explain.txt)"; fi
expect_error "--stream on with --time" "--stream on: --time renders passes over the whole film" cornell --stream on --time 1
expect_error "--stream on with a .film" "--stream on: outdir/x.film is the whole film" cornell --stream on -o outdir/x.film
expect_error "bad --stream" "--stream: 'yes' is not auto, on or off" cornell --stream yes
# A stop: the rows not rendered are black, the files complete (no checkpoint, no temporaries).
"$render" cornell --spp 100000 --width 64 --height 64 --stream on -o st.pfm -o st.png --quiet 2>st.txt &
pid=$!
sleep 1
kill -TERM $pid
wait $pid
rc=$?
if [ $rc -eq 143 ] && [ "$(wc -c <st.pfm)" -eq $((14 + 64 * 64 * 12)) ] && [ -s st.png ] &&
    grep -q "keeps no checkpoint" st.txt && [ ! -e st.checkpoint.film ] && [ -z "$(ls -A | grep -i tmp)" ]; then ok
else bad "streamed SIGTERM: rc $rc $(cat st.txt) $(ls -A)"; fi

# Shards merged in any order equal the single render bit for bit.
for k in 1 2 3; do "$render" $args --spp 2000 --shard $k/3 -o shard$k.film 2>/dev/null; done
for order in "1 2 3" "3 1 2" "2 3 1"; do
    files=""
    for k in $order; do files="$files shard$k.film"; done
    "$render" merge $files -o merged.pfm 2>/dev/null
    if cmp -s whole.pfm merged.pfm; then ok; else bad "merge order $order differs"; fi
done
"$render" merge shard1.film shard1.film -o dup.pfm 2>stderr.txt
if [ $? -eq 2 ] && grep -q "overlap" stderr.txt && [ ! -e dup.pfm ]; then ok; else bad "overlapping shards accepted"; fi
"$render" cornell-sun --width 48 --height 48 --spp 2000 --shard 1/3 -o sun1.film --quiet 2>/dev/null
"$render" merge shard2.film sun1.film -o mixed.pfm 2>stderr.txt
if [ $? -eq 2 ] && grep -q "another scene" stderr.txt; then ok; else bad "mixed-scene merge accepted"; fi

# render-mpi (the second argument, if built): 2 ranks on this machine give the bits of
# one process, for --spp, for the pass count the ranks agreed on under --time, and when
# resuming; bad input exits 2 with one line.
if [ -z "$render_mpi" ] || ! command -v mpirun >/dev/null; then
    echo "cli: render-mpi tests skipped (render-mpi not built or no mpirun)"
else
    # OpenMPI still holds memory of its unloaded plugins at exit, which LeakSanitizer
    # (SANITIZE=address) would report; the same code without MPI is leak-checked above.
    mpi=(env ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -np 2 "$render_mpi")
    "$render" $args --spp 37 -o single37.pfm 2>/dev/null
    "${mpi[@]}" $args --spp 37 -o mpi37.pfm 2>stderr.txt
    if [ $? -eq 0 ] && cmp -s single37.pfm mpi37.pfm; then ok; else bad "mpirun -np 2 differs: $(cat stderr.txt)"; fi
    "${mpi[@]}" $args --time 1 -o mpitime.pfm --stats mpitime.json 2>stderr.txt
    spp=$(sed -n 's/.*"spp": \([0-9]*\).*/\1/p' mpitime.json)
    "$render" $args --spp "${spp:-1}" -o singletime.pfm 2>/dev/null
    if cmp -s singletime.pfm mpitime.pfm; then ok; else bad "mpirun --time ($spp spp) differs: $(cat stderr.txt)"; fi
    "${mpi[@]}" $args --spp 2000 --resume cut.film -o mpiresumed.pfm 2>stderr.txt
    if cmp -s whole.pfm mpiresumed.pfm; then ok; else bad "mpirun --resume differs: $(cat stderr.txt)"; fi
    "${mpi[@]}" $big --resume cutbig.film -o mpiresumedbig.ppm 2>stderr.txt
    if cmp -s wholebig.ppm mpiresumedbig.ppm; then ok; else bad "mpirun --resume of a pass cut short differs: $(cat stderr.txt)"; fi
    "${mpi[@]}" missing.scene -o mpibad.png --quiet 2>stderr.txt
    rc=$?
    if [ $rc -eq 2 ] && [ "$(grep -c '^render: ' stderr.txt)" -eq 1 ] && grep -q "missing.scene: no such file" stderr.txt &&
        [ ! -e mpibad.png ]; then ok; else bad "mpirun bad input: rc $rc $(cat stderr.txt)"; fi
fi

rm -f cutbig.* wholebig.ppm resumedbig.ppm mpiresumedbig.ppm

# Benchmark mode on a tiny workload: a table, a JSON file, and each film's checksum
# equal to that of a normal render with the same settings (its --stats film_checksum).
"$render" --bench --bench-scale 0.001 --results bres >bench.txt 2>stderr.txt
rc=$?
json=$(ls bres/bench-*.json 2>/dev/null | head -1)
if [ $rc -eq 0 ] && [ -n "$json" ] && grep -q '^| cornell | pt-mis | sobol |' bench.txt &&
    grep -q '"checksums_agree": true}' "$json"; then ok; else bad "--bench: rc $rc $(cat stderr.txt)"; fi
for scene in cornell-area-spheres cornell; do
    row=$(grep '"integrator"' "$json" | grep "\"scene\": \"$scene\"" | head -1)
    size=$(echo "$row" | field width)
    "$render" $scene --width "$size" --height "$size" --spp "$(echo "$row" | field spp)" \
        --seed "$(echo "$row" | field seed)" --sampler "$(echo "$row" | field sampler)" \
        --integrator "$(echo "$row" | field integrator)" -o n.png --stats n.json --quiet 2>/dev/null
    want=$(echo "$row" | field checksum)
    if [ -n "$want" ] && [ "$(field film_checksum <n.json)" = "$want" ]; then ok
    else bad "--bench $scene checksum $want, normal render $(field film_checksum <n.json)"; fi
done
# --baseline: against the run just made, PASS; against copies of its JSON with a checksum
# changed (exit 4, the row named) and with every figure 1.25 and 2 times as high (the
# baseline faster: this run is 20% and 50% slower); bad baselines exit 2 before running.
# At this scale only the ray rows are judged (a render has one pass), and their bands are
# about 0.25 wide on a quiet machine: 20% shows as a geometric mean of about 0.8, which
# fails only where the band says it can be seen; 50% always fails.
baseline() {  # baseline NAME FILE: the run's exit status in rc, its verdict (last line) in verdict
    "$render" --bench --bench-scale 0.001 --results "b$1" --baseline "$2" >"$1.txt" 2>stderr.txt
    rc=$?
    verdict=$(tail -1 "$1.txt")
    mean=$(echo "$verdict" | sed -n 's/.*geometric means: ray kernels \([0-9.]*\) (noise \([0-9.]*\),.*/\1 \2/p')
}
# faster FACTOR: the bench JSON with every figure (and pass) FACTOR times as high.
faster() {
    perl -pe 's{("(?:pass_)?m(?:rays|paths)_per_second": )(\[[-0-9.eE, \[\]]*\])}
               {my ($key, $list) = ($1, $2); $key . ($list =~ s/([0-9.]+)/sprintf("%.4f", $1 * '"$1"')/ger)}ge' "$json"
}
baseline same "$json"
if [ $rc -eq 0 ] && echo "$verdict" | grep -q '^baseline: PASS, .*15 checksums equal$'; then ok
else bad "--baseline same build: rc $rc, $verdict $(cat stderr.txt)"; fi
sed '/"cornell-sun"/s/"checksum": "[0-9a-f]*"/"checksum": "0123456789abcdef"/' "$json" >changed.json
baseline changed changed.json
if [ $rc -eq 4 ] && echo "$verdict" | grep -q '^baseline: CHECKSUM CHANGED in 1 row .*: cornell-sun pt-mis independent (256x256, 1 spp, seed 1): 0123456789abcdef -> '
then ok; else bad "--baseline changed checksum: rc $rc, $verdict"; fi
faster 1.25 >faster.json
baseline slower faster.json
# The ray kernels' mean near 0.8; exit 3 exactly when it lies below 1 - its band or a figure
# fell under half (the renders are not judged at this scale). On a machine so busy that the
# band passes 0.5 the mean itself is noise (0.98 was seen beside three parallel builds):
# then only the exit status's agreement with the verdict is checked, and the run says so.
half=$(echo "$verdict" | grep -c "under half")
if [ -n "$mean" ] && awk -v m="${mean% *}" -v n="${mean#* }" -v rc=$rc -v half="$half" \
    'BEGIN { exit !((n >= 0.5 || (m > 0.6 && m < 0.95)) && (rc == 3) == (m < 1 - n || half) && (rc == 3 || rc == 0)) }'
then
    ok
    if awk -v n="${mean#* }" 'BEGIN { exit !(n >= 0.5) }'; then
        echo "cli: --baseline 20% slower: the machine was too busy to see it ($verdict)"
    fi
else bad "--baseline 20% slower: rc $rc, $verdict"; fi
faster 2 >twice.json
baseline half twice.json
# A machine so busy that the mean's band passes 0.5 (the run says how busy) cannot see even this.
if [ $rc -eq 3 ] && echo "$verdict" | grep -q '^baseline: SLOWER: the geometric means: ray kernels 0\.[3-6]'; then ok
elif [ $rc -eq 0 ] && awk -v n="${mean#* }" 'BEGIN { exit !(n >= 0.5) }'; then
    ok; echo "cli: --baseline 50% slower not flagged: the machine was too busy ($verdict)"
else bad "--baseline 50% slower: rc $rc, $verdict"; fi
"$render" --bench --bench-scale 0.001 --results bnone --baseline missing.json >/dev/null 2>stderr.txt
if [ $? -eq 2 ] && [ "$(cat stderr.txt)" = "render: missing.json: no such file" ] && [ ! -e bnone ]; then ok
else bad "--baseline missing file: $(cat stderr.txt)"; fi
head -c 300 "$json" >cut.json
"$render" --bench --bench-scale 0.001 --results bnone --baseline cut.json >/dev/null 2>stderr.txt
if [ $? -eq 2 ] && [ "$(wc -l <stderr.txt)" -eq 1 ] && grep -q "^render: cut.json:[0-9]*: " stderr.txt; then ok
else bad "--baseline cut file: $(cat stderr.txt)"; fi
"$render" --bench --bench-scale 0.002 --results bnone --baseline "$json" >/dev/null 2>stderr.txt
if [ $? -eq 2 ] && [ "$(wc -l <stderr.txt)" -eq 1 ] && grep -q "ran --bench-scale 0.001, this run 0.002" stderr.txt; then ok
else bad "--baseline other scale: $(cat stderr.txt)"; fi
"$render" --bench --bench-scale 0 >/dev/null 2>stderr.txt
if [ $? -eq 2 ] && [ "$(wc -l <stderr.txt)" -eq 1 ] && grep -q -- "--bench-scale" stderr.txt; then ok
else bad "--bench bad scale: $(cat stderr.txt)"; fi
"$render" --bench cornell >/dev/null 2>stderr.txt
if [ $? -eq 2 ] && grep -q "'cornell'" stderr.txt; then ok; else bad "--bench with a scene: $(cat stderr.txt)"; fi
# Ctrl-C stops it cleanly: exit 130, no results file.
"$render" --bench --results bint >/dev/null 2>stderr.txt &
pid=$!
sleep 1
kill -INT $pid
wait $pid
rc=$?
if [ $rc -eq 130 ] && [ -z "$(ls -A bint)" ] && grep -q "stopped by signal 2" stderr.txt; then ok
else bad "--bench SIGINT: rc $rc $(ls -A bint) $(cat stderr.txt)"; fi

"$render" --list-scenes >list.txt
if grep -q "^  cornell " list.txt && grep -q "cornell-background" list.txt; then ok; else bad "--list-scenes"; fi
"$render" --help >help.txt && grep -q -- "--integrator" help.txt && ok || bad "--help"

echo "cli: $pass passed, $fail failed"
[ $fail -eq 0 ]
