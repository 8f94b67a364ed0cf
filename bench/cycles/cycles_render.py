# Renders a scene of ours with Blender Cycles on the CPU, at spp 1, 2, 4, ..., N (or N
# alone), for bench/cycles/run.sh (make bench-cycles, make bench-cycles-agree): the .scene
# file's camera, film and environment, its OBJ meshes with their MTL materials and maps,
# glTF meshes and quads, as Cycles settings that match our renderer (bench/README.md,
# "Cycles side by side"). Writes OUT/cycles-tT-sppN.pfm and OUT/cycles-tT.csv, the
# rows bench/converge --peer reads. Runs inside Blender, whose Python needs numpy only
# for a glTF file (Blender's importer):
#
#   blender -b --factory-startup -noaudio --debug-cycles -t T -P bench/cycles/cycles_render.py -- \
#       --scene scenes/cornell-box.scene --spp 64 --threads T --out out/cycles [--size 512]
#
# (--debug-cycles makes Cycles log its render time, which this script reads.)
#
# OBJ scenes are built from the files here rather than with Blender's OBJ importer, so no
# axis conversion happens: Blender's world axes are used as ours (both right-handed). Up
# matters only for a sky: set_world turns our +Y-up directions into Blender's +Z-up ones
# for the environment, and add_gltf undoes the glTF importer's conversion.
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


# Only what the side-by-side scenes use: camera (eye, target or forward, up, fov), film,
# environment (scale, rotate), diffuse materials, quads, and OBJ or glTF meshes without
# transforms. Anything else is refused, never ignored.
def read_scene(path):
    scene = {"up": [0.0, 1.0, 0.0], "fov": 45.0, "size": (512, 512), "meshes": [], "environment": None,
             "materials": {}, "quads": []}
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
            scene["meshes"].append(os.path.join(os.path.dirname(path), rest[0]))
        elif key == "environment" and len(rest) in (1, 3, 5):
            options = dict(zip(rest[1::2], numbers(path, number, rest[2::2], len(rest) // 2)))
            if set(options) - {"scale", "rotate"}:
                fail("%s:%d: environment takes only scale and rotate here" % (path, number))
            scene["environment"] = (os.path.join(os.path.dirname(path), rest[0]),
                                    options.get("scale", 1.0), options.get("rotate", 0.0))
        elif key == "material" and len(rest) in (3, 5) and rest[1] == "kd":
            kd = numbers(path, number, rest[2:], 1)[0] if len(rest) == 3 else None
            scene["materials"][rest[0]] = {"kd": (kd,) * 3 if kd is not None else tuple(numbers(path, number, rest[2:], 3))}
        elif key == "quad" and len(rest) == 13 and rest[12] in scene["materials"]:
            corners = numbers(path, number, rest, 12)
            scene["quads"].append(([corners[3 * k:3 * k + 3] for k in range(4)], rest[12]))
        else:
            fail("%s:%d: only camera, film, environment, 'material NAME kd C', quad and plain mesh lines "
                 "are supported here" % (path, number))
    if not scene["meshes"] or "eye" not in scene:
        fail("%s: needs a camera with eye and a mesh line" % path)
    if "forward" not in scene:
        if "target" not in scene:
            fail("%s: the camera needs target or forward" % path)
        scene["forward"] = [t - e for t, e in zip(scene["target"], scene["eye"])]
    return scene


# Diffuse materials: Kd, Ke, and the maps map_Kd (sRGB colour), map_d (cut-out below 0.5)
# and norm (tangent-space normal map), each a bare file name without options.
def read_mtl(path):
    materials, current = {}, None
    for number, words in words_of(path):
        key = words[0]
        if key == "newmtl":
            current = materials.setdefault(words[1], {"kd": (0.0, 0.0, 0.0), "ke": (0.0, 0.0, 0.0)})
        elif key in ("Kd", "Ke") and current is not None:
            values = numbers(path, number, words[1:], 3 if len(words) > 2 else 1)
            current[key.lower()] = tuple(values * 3 if len(values) == 1 else values)
        elif key in ("map_Kd", "map_d", "norm") and current is not None:
            if len(words) != 2:
                fail("%s:%d: %s options are not supported here" % (path, number, key))
            current[key] = os.path.join(os.path.dirname(path), words[1])
        elif key == "illum":
            if words[1] not in ("0", "1"):
                fail("%s:%d: only diffuse materials (illum 0 or 1) are supported here" % (path, number))
        elif key not in ("newmtl", "Ka"):
            fail("%s:%d: '%s' is not supported here" % (path, number, key))
    return materials


# Vertices, uvs, and faces as (corner indices, uv indices or None, material name). Faces
# are split as our loaders split a quad (0 1 2, 0 2 3), so a slightly non-planar quad
# (the Cornell box's red wall) gives the same two triangles in both renderers.
def read_obj(path):
    vertices, uvs, triangles, material, library = [], [], [], None, None

    def index(word, count):
        i = int(word)
        return i - 1 if i > 0 else count + i

    for number, words in words_of(path):
        key = words[0]
        if key == "v":
            vertices.append(numbers(path, number, words[1:], 3))
        elif key == "vt":
            uvs.append(numbers(path, number, words[1:], 2))
        elif key == "f":
            fields = [w.split("/") for w in words[1:]]
            corners = [index(f[0], len(vertices)) for f in fields]
            textured = all(len(f) > 1 and f[1] for f in fields)
            corner_uvs = [index(f[1], len(uvs)) for f in fields] if textured else None
            if len(corners) > 4:
                fail("%s:%d: faces of more than 4 corners are not supported here" % (path, number))
            for k in range(1, len(corners) - 1):
                triangles.append(((corners[0], corners[k], corners[k + 1]),
                                  (corner_uvs[0], corner_uvs[k], corner_uvs[k + 1]) if textured else None,
                                  material))
        elif key == "usemtl":
            material = words[1]
        elif key == "mtllib":
            library = os.path.join(os.path.dirname(path), words[1])
        elif key not in ("o", "g", "s", "vn"):
            fail("%s:%d: '%s' is not supported here" % (path, number, key))
    return vertices, uvs, triangles, library


# An image of ours as an Image Texture node on the mesh's UV map: colour maps sRGB, data
# maps Non-Color, bilinear (ours at the finest level: the scenes' maps are magnified),
# repeating. Cycles keeps an 8-bit sRGB image as bytes and decodes after interpolating
# (NODE_IMAGE_COMPRESS_AS_SRGB, kernel/svm/image.h), ours decodes each texel first: the
# same on a smooth map, darker in Cycles between two very different texels
# (bench/README.md).
def image_node(nodes, path, colour):
    node = nodes.new("ShaderNodeTexImage")
    node.image = bpy.data.images.load(os.path.abspath(path), check_existing=True)
    node.image.colorspace_settings.name = "sRGB" if colour else "Non-Color"
    node.interpolation, node.extension = "Linear", "REPEAT"
    return node


# Diffuse BSDF plus, for an emitter, an Emission of strength 1 x colour (its radiance,
# as our Ke) on the front side only (ours are one-sided; Cycles' are two-sided unless
# masked by Backfacing). Maps: map_Kd times Kd; norm through a tangent-space Normal Map
# node (OpenGL +Y, as ours; Cycles' tangents are MikkTSpace's, which on the scenes' flat
# quads are dp/du as ours); map_d as a Transparent BSDF where it is below 0.5 (ours cuts
# out there).
def make_material(name, kd, ke, maps=None):
    maps = maps or {}
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nodes, links = m.node_tree.nodes, m.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (*kd, 1.0)
    diffuse.inputs["Roughness"].default_value = 0.0  # Lambert, not Oren-Nayar
    if "map_Kd" in maps:
        times = nodes.new("ShaderNodeMixRGB")
        times.blend_type, times.inputs["Fac"].default_value = "MULTIPLY", 1.0
        times.inputs["Color1"].default_value = (*kd, 1.0)
        links.new(image_node(nodes, maps["map_Kd"], True).outputs["Color"], times.inputs["Color2"])
        links.new(times.outputs["Color"], diffuse.inputs["Color"])
    if "norm" in maps:
        normal = nodes.new("ShaderNodeNormalMap")
        normal.space, normal.uv_map = "TANGENT", "uv"
        links.new(image_node(nodes, maps["norm"], False).outputs["Color"], normal.inputs["Color"])
        links.new(normal.outputs["Normal"], diffuse.inputs["Normal"])
    shader = diffuse.outputs["BSDF"]
    if "map_d" in maps:
        solid = nodes.new("ShaderNodeMath")
        solid.operation, solid.inputs[1].default_value = "GREATER_THAN", 0.5
        links.new(image_node(nodes, maps["map_d"], False).outputs["Color"], solid.inputs[0])
        cut = nodes.new("ShaderNodeMixShader")
        links.new(solid.outputs["Value"], cut.inputs["Fac"])
        links.new(nodes.new("ShaderNodeBsdfTransparent").outputs["BSDF"], cut.inputs[1])
        links.new(shader, cut.inputs[2])
        shader = cut.outputs["Shader"]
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
def add_obj(scene, path, scale):
    vertices, uvs, triangles, library = read_obj(path)
    vertices = [[scale * c for c in v] for v in vertices]
    library_materials = read_mtl(library) if library else {}
    names = sorted({name for _, _, name in triangles}, key=lambda n: (n is None, n or ""))
    mesh = bpy.data.meshes.new("mesh")
    mesh.from_pydata(vertices, [], [corners for corners, _, _ in triangles])
    for name in names:
        values = library_materials.get(name, {"kd": (0.5, 0.5, 0.5), "ke": (0.0, 0.0, 0.0)})
        mesh.materials.append(make_material(name or "default", values["kd"], values["ke"], values))
    for polygon, (_, _, name) in zip(mesh.polygons, triangles):
        polygon.material_index = names.index(name)
        polygon.use_smooth = False
    if any(corner_uvs for _, corner_uvs, _ in triangles):
        layer = mesh.uv_layers.new(name="uv")
        for polygon, (_, corner_uvs, _) in zip(mesh.polygons, triangles):
            for loop, uv in zip(polygon.loop_indices, corner_uvs or (None,) * 3):
                layer.data[loop].uv = uvs[uv] if uv is not None else (0.0, 0.0)
    mesh.update()
    scene.collection.objects.link(bpy.data.objects.new("mesh", mesh))


# A glTF file through Blender's importer (io_scene_gltf2; needs numpy), which turns glTF's
# +Y up into Blender's +Z up: turned back here, as the rest of the scene keeps our axes.
# Its materials are Principled BSDFs; with metallic 1 that is a GGX lobe of colour
# baseColor with a Fresnel rising to white at grazing, as glTF's (bench/README.md).
def add_gltf(scene, path, scale):
    try:
        import numpy
    except ImportError:
        fail("%s: Blender's glTF importer needs numpy (apt-get install python3-numpy)" % path)
    if "bool" not in vars(numpy):  # Blender 3.4's importer still says np.bool, gone in numpy 1.24
        numpy.bool = bool
    before = set(bpy.data.objects)
    result = bpy.ops.import_scene.gltf(filepath=os.path.abspath(path))
    if "FINISHED" not in result:
        fail("%s: Blender's glTF importer failed" % path)
    back = Matrix.Scale(scale, 4) @ Matrix.Rotation(-math.pi / 2, 4, "X")
    for o in set(bpy.data.objects) - before:
        if o.parent is None:
            o.matrix_world = back @ o.matrix_world
    for m in bpy.data.materials:
        for node in (m.node_tree.nodes if m.node_tree else []):
            if node.type == "BSDF_PRINCIPLED":
                node.distribution = "GGX"  # single scattering, as ours


def add_quads(scene, quads, materials, scale):
    names = sorted(materials)
    mesh = bpy.data.meshes.new("quads")
    mesh.from_pydata([[scale * c for c in p] for corners, _ in quads for p in corners], [],
                     [(4 * k, 4 * k + 1, 4 * k + 2, 4 * k + 3) for k in range(len(quads))])
    for name in names:
        mesh.materials.append(make_material(name, materials[name]["kd"], (0.0, 0.0, 0.0)))
    for polygon, (_, name) in zip(mesh.polygons, quads):
        polygon.material_index = names.index(name)
    mesh.update()
    scene.collection.objects.link(bpy.data.objects.new("quads", mesh))


# Our environment on Blender's world: an Environment Texture (equirectangular, Linear
# colour space, Closest: ours takes the nearest texel) times scale. Ours maps a direction
# as Blender does after a Z-up to Y-up export (scenes/README.md, "environment"); the scene
# here keeps our Y-up axes, so a Mapping node turns our direction into Blender's Z-up one,
# (x, y, z) -> (x, -z, y), a quarter turn about X, after our `rotate` about +Y (which is
# Blender's Z after that turn).
def set_world(scene, environment):
    world = bpy.data.worlds.new("world")
    scene.world = world
    if environment is None:  # rays that leave the scene see black, as ours (no background)
        world.use_nodes = False
        world.color = (0.0, 0.0, 0.0)
        return
    path, strength, rotate = environment
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    nodes.clear()
    coordinates = nodes.new("ShaderNodeTexCoord")
    mapping = nodes.new("ShaderNodeMapping")
    mapping.vector_type = "VECTOR"
    mapping.inputs["Rotation"].default_value = (math.pi / 2, 0.0, -math.radians(rotate))
    texture = nodes.new("ShaderNodeTexEnvironment")
    texture.image = bpy.data.images.load(os.path.abspath(path))
    texture.image.colorspace_settings.name = "Linear"
    texture.interpolation, texture.projection = "Closest", "EQUIRECTANGULAR"
    background = nodes.new("ShaderNodeBackground")
    background.inputs["Strength"].default_value = strength
    out = nodes.new("ShaderNodeOutputWorld")
    links.new(coordinates.outputs["Generated"], mapping.inputs["Vector"])
    links.new(mapping.outputs["Vector"], texture.inputs["Vector"])
    links.new(texture.outputs["Color"], background.inputs["Color"])
    links.new(background.outputs["Background"], out.inputs["Surface"])


def build_scene(description, scale):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    for path in description["meshes"]:
        (add_gltf if path.lower().endswith((".gltf", ".glb")) else add_obj)(scene, path, scale)
    if description["quads"]:
        add_quads(scene, description["quads"], description["materials"], scale)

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

    set_world(scene, description["environment"])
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
    parser.add_argument("--seed", type=int, default=0, help="Cycles' seed (another one: an independent image)")
    parser.add_argument("--last-only", action="store_true", help="render only the last checkpoint, SPP")
    a = parser.parse_args(argv)
    description = read_scene(a.scene)
    width, height = (a.size, a.size) if a.size > 0 else description["size"]
    name = a.name or os.path.splitext(os.path.basename(a.scene))[0]
    os.makedirs(a.out, exist_ok=True)
    scene = build_scene(description, a.scale)
    configure(scene, width, height, a.threads)
    scene.cycles.sample_offset = a.sample_offset
    scene.cycles.seed = a.seed
    method = "cycles" if a.sample_offset == 0 else "cycles-offset%d" % a.sample_offset

    # A 1-sample warm-up render first (not recorded), so no checkpoint pays for
    # loading the kernels; then every checkpoint is a fresh render of that many samples.
    rows = ["scene,method,threads,spp,seconds,image"]
    checkpoints = [a.spp] if a.last_only else [1 << k for k in range(31) if (1 << k) <= a.spp]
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
