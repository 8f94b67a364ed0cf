# Renders a scene of ours with Blender Cycles on the CPU, at spp 1, 2, 4, ..., N, for
# bench/cycles/run.sh (make bench-cycles): the .scene file's camera and film, its OBJ
# mesh and MTL materials, as Cycles settings that match our renderer (bench/README.md,
# "Cycles side by side"). Writes OUT/cycles-tT-sppN.pfm and OUT/cycles-tT.csv, the
# rows bench/converge --peer reads. Runs inside Blender, whose Python has no numpy:
#
#   blender -b --factory-startup -noaudio --debug-cycles -t T -P bench/cycles/cycles_render.py -- \
#       --scene scenes/cornell-box.scene --spp 64 --threads T --out out/cycles [--size 512]
#
# (--debug-cycles makes Cycles log its render time, which this script reads.)
#
# The scene is built from the files here rather than with Blender's OBJ importer, so no
# axis conversion happens: Blender's world axes are used as ours (both right-handed,
# and which way is up does not matter without a sky).
import argparse
import array
import math
import os
import sys
import time

import bpy
from mathutils import Matrix, Vector


def fail(message):
    print("cycles_render: " + message, file=sys.stderr)
    sys.exit(2)


def words_of(path):
    try:
        with open(path) as f:
            for number, line in enumerate(f, 1):
                words = line.split("#", 1)[0].split()
                if words:
                    yield number, words
    except OSError as e:
        fail("cannot read %s: %s" % (path, e.strerror))


def numbers(path, number, words, count):
    try:
        values = [float(w) for w in words[:count]]
    except ValueError:
        values = []
    if len(values) != count:
        fail("%s:%d: expected %d numbers" % (path, number, count))
    return values


# Only what a camera-and-mesh scene uses: camera (eye, target or forward, up, fov),
# film and mesh without transforms. Anything else is refused, never ignored.
def read_scene(path):
    scene = {"up": [0.0, 1.0, 0.0], "fov": 45.0, "size": (512, 512), "mesh": None}
    for number, words in words_of(path):
        key, rest = words[0], words[1:]
        if key == "camera":
            i = 0
            while i < len(rest):
                name = rest[i]
                if name in ("eye", "target", "forward", "up"):
                    scene[name] = numbers(path, number, rest[i + 1:], 3)
                    i += 4
                elif name == "fov":
                    scene["fov"] = numbers(path, number, rest[i + 1:], 1)[0]
                    i += 2
                else:
                    fail("%s:%d: camera option '%s' is not supported here" % (path, number, name))
        elif key == "film":
            w, h = numbers(path, number, rest, 2)
            scene["size"] = (int(w), int(h))
        elif key == "mesh" and len(rest) == 1:
            scene["mesh"] = os.path.join(os.path.dirname(path), rest[0])
        else:
            fail("%s:%d: only camera, film and a plain mesh line are supported here" % (path, number))
    if scene["mesh"] is None or "eye" not in scene:
        fail("%s: needs a camera with eye and a mesh line" % path)
    if "forward" not in scene:
        if "target" not in scene:
            fail("%s: the camera needs target or forward" % path)
        scene["forward"] = [t - e for t, e in zip(scene["target"], scene["eye"])]
    return scene


def read_mtl(path):
    materials, current = {}, None
    for number, words in words_of(path):
        key = words[0]
        if key == "newmtl":
            current = materials.setdefault(words[1], {"kd": (0.0, 0.0, 0.0), "ke": (0.0, 0.0, 0.0)})
        elif key in ("Kd", "Ke") and current is not None:
            values = numbers(path, number, words[1:], 3 if len(words) > 2 else 1)
            current[key.lower()] = tuple(values * 3 if len(values) == 1 else values)
        elif key == "illum":
            if words[1] not in ("0", "1"):
                fail("%s:%d: only diffuse materials (illum 0 or 1) are supported here" % (path, number))
        elif key not in ("newmtl", "Ka"):
            fail("%s:%d: '%s' is not supported here" % (path, number, key))
    return materials


# Vertices, and faces as (corner indices, material name). Faces are split as our
# loaders split a quad (0 1 2, 0 2 3), so a slightly non-planar quad (the Cornell
# box's red wall) gives the same two triangles in both renderers.
def read_obj(path):
    vertices, triangles, material, library = [], [], None, None
    for number, words in words_of(path):
        key = words[0]
        if key == "v":
            vertices.append(numbers(path, number, words[1:], 3))
        elif key == "f":
            corners = [int(w.split("/")[0]) for w in words[1:]]
            corners = [c - 1 if c > 0 else len(vertices) + c for c in corners]
            if len(corners) > 4:
                fail("%s:%d: faces of more than 4 corners are not supported here" % (path, number))
            for k in range(1, len(corners) - 1):
                triangles.append(((corners[0], corners[k], corners[k + 1]), material))
        elif key == "usemtl":
            material = words[1]
        elif key == "mtllib":
            library = os.path.join(os.path.dirname(path), words[1])
        elif key not in ("o", "g", "s", "vn", "vt"):
            fail("%s:%d: '%s' is not supported here" % (path, number, key))
    return vertices, triangles, library


# Diffuse BSDF plus, for an emitter, an Emission of strength 1 x colour (its radiance,
# as our Ke) on the front side only (ours are one-sided; Cycles' are two-sided unless
# masked by Backfacing).
def make_material(name, kd, ke):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nodes, links = m.node_tree.nodes, m.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (*kd, 1.0)
    diffuse.inputs["Roughness"].default_value = 0.0  # Lambert, not Oren-Nayar
    shader = diffuse.outputs["BSDF"]
    if max(ke) > 0.0:
        peak = max(ke)
        emission = nodes.new("ShaderNodeEmission")
        emission.inputs["Color"].default_value = (*(c / peak for c in ke), 1.0)
        emission.inputs["Strength"].default_value = peak
        black = nodes.new("ShaderNodeEmission")
        black.inputs["Strength"].default_value = 0.0
        geometry = nodes.new("ShaderNodeNewGeometry")
        front = nodes.new("ShaderNodeMixShader")
        links.new(geometry.outputs["Backfacing"], front.inputs["Fac"])
        links.new(emission.outputs["Emission"], front.inputs[1])
        links.new(black.outputs["Emission"], front.inputs[2])
        add = nodes.new("ShaderNodeAddShader")
        links.new(diffuse.outputs["BSDF"], add.inputs[0])
        links.new(front.outputs["Shader"], add.inputs[1])
        shader = add.outputs["Shader"]
    links.new(shader, out.inputs["Surface"])
    return m


# scale: Blender units (metres) per scene unit. Radiance does not depend on it, but
# Cycles 3.4 does: its choice between solid-angle and area sampling of a triangle light
# (kernel/light/light.h, triangle_light_sample) compares an edge length with a
# distance divided by twice the area, which is not scale invariant. The Cornell box in
# millimetres gets solid-angle sampling everywhere and a 0.2% darker image; in metres
# (0.001), area sampling as ours, and our image (bench/README.md, "Cycles side by side").
def build_scene(description, scale):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    vertices, triangles, library = read_obj(description["mesh"])
    vertices = [[scale * c for c in v] for v in vertices]
    library_materials = read_mtl(library) if library else {}
    names = sorted({name for _, name in triangles}, key=lambda n: (n is None, n or ""))
    mesh = bpy.data.meshes.new("mesh")
    mesh.from_pydata(vertices, [], [corners for corners, _ in triangles])
    for name in names:
        values = library_materials.get(name, {"kd": (0.5, 0.5, 0.5), "ke": (0.0, 0.0, 0.0)})
        mesh.materials.append(make_material(name or "default", values["kd"], values["ke"]))
    for polygon, (_, name) in zip(mesh.polygons, triangles):
        polygon.material_index = names.index(name)
        polygon.use_smooth = False
    mesh.update()
    scene.collection.objects.link(bpy.data.objects.new("mesh", mesh))

    # Pinhole camera: Blender's looks along its local -z with +y up and +x right,
    # ours along forward with right = forward x up, the same right-handed frame.
    forward = Vector(description["forward"]).normalized()
    right = forward.cross(Vector(description["up"])).normalized()
    up = right.cross(forward)
    camera = bpy.data.cameras.new("camera")
    camera.type = "PERSP"
    camera.sensor_fit = "VERTICAL"  # our fov is vertical whatever the aspect
    camera.angle_y = math.radians(description["fov"])
    camera.shift_x = camera.shift_y = 0.0
    camera.clip_start, camera.clip_end = 1e-6, 1e9  # nothing of the scene clipped
    camera_object = bpy.data.objects.new("camera", camera)
    camera_object.matrix_world = Matrix((
        (right.x, up.x, -forward.x, scale * description["eye"][0]),
        (right.y, up.y, -forward.y, scale * description["eye"][1]),
        (right.z, up.z, -forward.z, scale * description["eye"][2]),
        (0.0, 0.0, 0.0, 1.0)))
    scene.collection.objects.link(camera_object)
    scene.camera = camera_object

    # Rays that leave the box see black, as ours (no background).
    world = bpy.data.worlds.new("world")
    world.use_nodes = False
    world.color = (0.0, 0.0, 0.0)
    scene.world = world
    return scene


def configure(scene, width, height, threads):
    render, cycles = scene.render, scene.cycles
    render.engine = "CYCLES"
    cycles.device = "CPU"
    render.resolution_x, render.resolution_y, render.resolution_percentage = width, height, 100
    render.pixel_aspect_x = render.pixel_aspect_y = 1.0
    render.threads_mode, render.threads = "FIXED", threads
    render.use_motion_blur = render.use_border = False
    render.use_compositing = render.use_sequencer = False
    render.film_transparent = False
    # Box filter one pixel wide: each sample uniform in its own pixel, as ours.
    cycles.pixel_filter_type, cycles.filter_width = "BOX", 1.0
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    scene.view_layers[0].cycles.use_denoising = False
    cycles.seed, cycles.use_animated_seed = 0, False
    # Cycles 3.4 puts sample 0 of every pixel at its centre (rand_filter = (0.5, 0.5) in
    # kernel/integrator/init_from_camera.h), so an N-sample pixel is biased by about 1/N
    # where an edge crosses it; main() sets sample_offset (default 0, Cycles' own).
    # Path length as unlimited as Cycles allows (1024 segments of each kind); Cycles'
    # own Russian roulette ends the paths, as ours does.
    cycles.max_bounces = cycles.diffuse_bounces = cycles.glossy_bounces = 1024
    cycles.transmission_bounces = cycles.volume_bounces = cycles.transparent_max_bounces = 1024
    cycles.min_light_bounces = cycles.min_transparent_bounces = 0
    # No clamping, no blurring, no light-sample threshold: an unbiased estimator.
    cycles.sample_clamp_direct = cycles.sample_clamp_indirect = 0.0
    cycles.blur_glossy = 0.0
    cycles.caustics_reflective = cycles.caustics_refractive = True
    cycles.light_sampling_threshold = 0.0
    cycles.film_exposure = 1.0
    # Standard view, no look: only what is displayed; the EXR holds the linear radiance.
    scene.display_settings.display_device = "sRGB"
    scene.view_settings.view_transform, scene.view_settings.look = "Standard", "None"
    scene.view_settings.exposure, scene.view_settings.gamma = 0.0, 1.0
    image = render.image_settings
    image.file_format, image.color_mode, image.color_depth, image.exr_codec = "OPEN_EXR", "RGB", "32", "NONE"


# Linear float PFM, bottom row first: Blender's pixel buffers start at the bottom row
# too, so the rows go out in their order; RGBA becomes RGB.
def exr_to_pfm(exr, pfm):
    image = bpy.data.images.load(exr)
    width, height = image.size
    rgba = array.array("f", bytes(4 * 4 * width * height))
    image.pixels.foreach_get(rgba)
    bpy.data.images.remove(image)
    rgb = array.array("f", bytes(4 * 3 * width * height))
    for channel in range(3):
        rgb[channel::3] = rgba[channel::4]
    if sys.byteorder != "little":
        rgb.byteswap()
    with open(pfm, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (width, height))
        f.write(rgb.tobytes())
    return sum(rgb) / len(rgb)


# Cycles' own clock: with --debug-cycles its session logs "Render time (without
# synchronization): S" to stderr after each render: the path tracing alone, without
# Blender's start-up, the scene export and BVH build, or writing the image. The log
# goes to a file for the call, and is read back.
def cycles_log(call):
    sys.stderr.flush()
    saved = os.dup(2)
    with open(os.path.join(bpy.app.tempdir or "/tmp", "cycles_render.log"), "w+") as log:
        os.dup2(log.fileno(), 2)
        try:
            call()
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
        log.seek(0)
        return log.read()


def render_seconds(log):
    key = "Render time (without synchronization):"
    lines = [line for line in log.splitlines() if key in line]
    if not lines:
        fail("Cycles logged no render time: run Blender with --debug-cycles")
    return float(lines[-1].split(key)[1])


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="cycles_render.py")
    parser.add_argument("--scene", required=True)
    parser.add_argument("--spp", type=int, default=64, help="the last checkpoint (1, 2, 4, ... up to it)")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--size", type=int, default=0, help="width and height instead of the film's")
    parser.add_argument("--name", default="", help="the scene's name in the CSV (default: the file's stem)")
    parser.add_argument("--out", default="out/cycles")
    parser.add_argument("--scale", type=float, default=0.001,
                        help="Blender units per scene unit (default: scene in mm, Blender in m)")
    parser.add_argument("--sample-offset", type=int, default=0,
                        help="samples to skip: 1 skips the first, which Cycles puts at every pixel's centre")
    a = parser.parse_args(argv)
    description = read_scene(a.scene)
    width, height = (a.size, a.size) if a.size > 0 else description["size"]
    name = a.name or os.path.splitext(os.path.basename(a.scene))[0]
    os.makedirs(a.out, exist_ok=True)
    scene = build_scene(description, a.scale)
    configure(scene, width, height, a.threads)
    scene.cycles.sample_offset = a.sample_offset
    method = "cycles" if a.sample_offset == 0 else "cycles-offset%d" % a.sample_offset

    # A 1-sample warm-up render first (not recorded), so no checkpoint pays for
    # loading the kernels; then every checkpoint is a fresh render of that many samples.
    rows = ["scene,method,threads,spp,seconds,image"]
    checkpoints = [1 << k for k in range(31) if (1 << k) <= a.spp]
    for index, spp in enumerate([1] + checkpoints):
        scene.cycles.samples = spp
        exr = os.path.join(a.out, "cycles-t%d-spp%d.exr" % (a.threads, spp))
        scene.render.filepath = exr
        wall = time.perf_counter()
        log = cycles_log(lambda: bpy.ops.render.render(write_still=True))
        wall = time.perf_counter() - wall
        seconds = render_seconds(log)
        pfm = exr[:-4] + ".pfm"
        mean = exr_to_pfm(exr, pfm)
        os.remove(exr)
        if index == 0:
            os.remove(pfm)
            continue
        rows.append("%s,%s,%d,%d,%.6f,%s" % (name, method, a.threads, spp, seconds, os.path.basename(pfm)))
        print("cycles_render: %s %dx%d, %d thread(s), %d spp: %.3f s rendering (%.3f s with sync and output), mean %.6g"
              % (name, width, height, a.threads, spp, seconds, wall, mean), file=sys.stderr)
    with open(os.path.join(a.out, "cycles-t%d.csv" % a.threads), "w") as f:
        f.write("\n".join(rows) + "\n")


try:
    main()
except SystemExit:
    raise
except Exception as e:  # one line for people, non-zero exit
    fail("%s: %s" % (type(e).__name__, e))
