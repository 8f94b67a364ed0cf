# Writes the two scenes of make bench-cycles-agree (bench/README.md, "Cycles side by
# side: textures and environment"): their images, generated here, and the glTF file.
# Plain Python 3 (no numpy, no PIL), deterministic; run from the repository root:
#
#   python3 bench/cycles/make_scenes.py
#
# scenes/cycles-textured.*: an OBJ floor with a colour map (a smooth checker, red
# varying with u and blue with v, so a flipped axis shows) and a normal map (domes, so a flipped green channel
# lights them from the other side), a panel cut out by an alpha mask, a lamp.
# scenes/cycles-metal.*: a glTF rough metal sphere and box on a diffuse floor under an
# equirectangular sky with an off-centre sun and a warm side (an asymmetric map, so a
# turned or mirrored mapping shows).
import base64
import json
import math
import os
import struct
import zlib

SCENES = "scenes"
TEXTURES = os.path.join(SCENES, "textures")


def write_png(path, width, height, channels, pixel):
    """pixel(x, y) -> tuple of channels in 0..255; y = 0 is the top row, as PNG stores it."""
    rows = b"".join(b"\0" + bytes(c for x in range(width) for c in pixel(x, y)) for y in range(height))
    colour_type = {1: 0, 3: 2}[channels]

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(rows, 9)))
        f.write(chunk(b"IEND", b""))


def write_hdr(path, width, height, radiance):
    """Flat (not run-length encoded) Radiance RGBE, top row first; radiance(x, y) -> (r, g, b)."""
    with open(path, "wb") as f:
        f.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (height, width))
        for y in range(height):
            for x in range(width):
                rgb = radiance(x, y)
                peak = max(rgb)
                if peak < 1e-32:
                    f.write(b"\0\0\0\0")
                    continue
                mantissa, exponent = math.frexp(peak)
                scale = mantissa * 256.0 / peak
                f.write(bytes([int(c * scale) for c in rgb] + [exponent + 128]))


# Colour map, 128 x 128: a smooth 4 x 4 checker (a product of sines), its red a sine of u
# and its blue a sine of v, so a flipped axis shows (v counts up from the bottom row).
# Smooth and seamless, because at a hard edge or a wrap seam the renderers' filters
# differ: Cycles interpolates 8-bit sRGB texels before decoding them (bench/README.md),
# ours after.
def checker(x, y):
    u, v = (x + 0.5) / 128, 1.0 - (y + 0.5) / 128
    base = 0.62 + 0.3 * math.sin(2.0 * math.pi * 4 * u) * math.sin(2.0 * math.pi * 4 * v)
    red, blue = 0.6 + 0.35 * math.sin(2.0 * math.pi * u), 0.6 + 0.35 * math.sin(2.0 * math.pi * v)
    return (int(255 * base * red), int(255 * base * 0.6), int(255 * base * blue))


# Normal map, 128 x 128: a 4 x 4 grid of domes, the normal tilting outward by up to 15
# degrees (0 at each dome's centre and rim), OpenGL convention: +x red toward +u, +y green
# toward +v. The camera and the lamp stay more than 20 degrees above the floor, so
# neither sees a normal turned away from it: there the renderers differ (ours |cos|
# against the shading normal, Cycles 0 for the light and a normal bent toward the
# viewer, bench/README.md).
def domes(x, y):
    u, v = (x + 0.5) / 128, 1.0 - (y + 0.5) / 128
    cu, cv = (u * 4) % 1.0 - 0.5, (v * 4) % 1.0 - 0.5
    r = math.hypot(cu, cv)
    n = (0.0, 0.0, 1.0)
    if r < 0.4:
        tilt = math.radians(15.0) * math.sin(math.pi * r / 0.4)
        n = (math.sin(tilt) * cu / max(r, 1e-9), math.sin(tilt) * cv / max(r, 1e-9), math.cos(tilt))
    return tuple(int(round(255 * (0.5 * c + 0.5))) for c in n)


# Alpha mask, 64 x 64 grey: 0 in three round holes and a slot, 255 elsewhere (only 0 and
# 255, so a cut-out at 0.5 and Cycles' fractional transparency agree).
def mask(x, y):
    u, v = (x + 0.5) / 64, 1.0 - (y + 0.5) / 64
    holes = [(0.25, 0.7, 0.14), (0.7, 0.75, 0.1), (0.45, 0.35, 0.18)]
    inside = any(math.hypot(u - a, v - b) < r for a, b, r in holes) or (0.1 < u < 0.9 and 0.08 < v < 0.14)
    return (0 if inside else 255,)


# Sky, 256 x 128 equirectangular: zenith blue to a pale horizon, a dark ground, a warm
# tint on the left half of the image, and a sun of radius 4 degrees at elevation 35,
# a quarter of the image left of the centre.
def sky(x, y):
    u, v = (x + 0.5) / 256, 1.0 - (y + 0.5) / 128
    elevation = (v - 0.5) * math.pi
    azimuth = (u - 0.5) * 2.0 * math.pi
    if elevation < 0.0:
        rgb = [0.08, 0.07, 0.06]
    else:
        t = math.sin(elevation)
        rgb = [0.9 - 0.7 * t, 1.0 - 0.5 * t, 1.2 - 0.2 * t]
    warm = max(0.0, -math.sin(azimuth))
    rgb = [rgb[0] * (1 + 0.8 * warm), rgb[1] * (1 + 0.2 * warm), rgb[2]]
    sun_az, sun_el = -0.25 * 2.0 * math.pi, math.radians(35.0)
    cos_angle = (math.cos(elevation) * math.cos(sun_el) * math.cos(azimuth - sun_az) +
                 math.sin(elevation) * math.sin(sun_el))
    if cos_angle > math.cos(math.radians(4.0)):
        rgb = [150.0, 140.0, 120.0]
    return rgb


def accessor_bytes(values, fmt):
    return b"".join(struct.pack("<" + fmt, *v) if isinstance(v, tuple) else struct.pack("<" + fmt, v) for v in values)


def sphere(rings, segments):
    positions, normals, indices = [], [], []
    for i in range(rings + 1):
        theta = math.pi * i / rings
        for j in range(segments + 1):
            phi = 2.0 * math.pi * j / segments
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            positions.append(n)
            normals.append(n)
    for i in range(rings):
        for j in range(segments):
            a, b = i * (segments + 1) + j, (i + 1) * (segments + 1) + j
            if i > 0:
                indices.append((a, b, a + 1))
            if i < rings - 1:
                indices.append((a + 1, b, b + 1))
    return positions, normals, indices


def cube():
    positions, normals, indices = [], [], []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = [0.0, 0.0, 0.0]
            n[axis] = sign
            s, t = [0.0] * 3, [0.0] * 3
            s[(axis + 1) % 3], t[(axis + 2) % 3] = 1.0, sign
            base = len(positions)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                positions.append(tuple(0.5 * (n[k] + a * s[k] + b * t[k]) for k in range(3)))
                normals.append(tuple(n))
            indices += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return positions, normals, indices


def write_gltf(path):
    meshes, buffer, views, accessors = [], b"", [], []

    def add(values, fmt, kind, count, target, extra=None):
        nonlocal buffer
        data = accessor_bytes(values, fmt)
        views.append({"buffer": 0, "byteOffset": len(buffer), "byteLength": len(data), "target": target})
        buffer += data + b"\0" * (-len(data) % 4)
        accessor = {"bufferView": len(views) - 1, "componentType": 5126 if fmt[0] == "f" else 5125,
                    "count": count, "type": kind}
        accessor.update(extra or {})
        accessors.append(accessor)
        return len(accessors) - 1

    for material, (positions, normals, indices) in enumerate((sphere(24, 48), cube())):
        bounds = {"min": [min(p[k] for p in positions) for k in range(3)],
                  "max": [max(p[k] for p in positions) for k in range(3)]}
        p = add(positions, "fff", "VEC3", len(positions), 34962, bounds)
        n = add(normals, "fff", "VEC3", len(normals), 34962)
        i = add([k for tri in indices for k in tri], "I", "SCALAR", 3 * len(indices), 34963)
        meshes.append({"primitives": [{"attributes": {"POSITION": p, "NORMAL": n}, "indices": i,
                                       "material": material}]})
    gltf = {
        "asset": {"version": "2.0", "generator": "rt bench/cycles/make_scenes.py"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"name": "copper sphere", "mesh": 0, "translation": [-0.55, 0.5, 0.0], "scale": [0.5, 0.5, 0.5]},
            {"name": "steel box", "mesh": 1, "translation": [0.6, 0.35, 0.2],
             "rotation": [0.0, math.sin(math.radians(15)), 0.0, math.cos(math.radians(15))],
             "scale": [0.7, 0.7, 0.7]},
        ],
        "meshes": meshes,
        "materials": [
            {"name": "rough copper", "pbrMetallicRoughness": {
                "baseColorFactor": [0.95, 0.64, 0.54, 1.0], "metallicFactor": 1.0, "roughnessFactor": 0.45}},
            {"name": "rough steel", "pbrMetallicRoughness": {
                "baseColorFactor": [0.8, 0.8, 0.82, 1.0], "metallicFactor": 1.0, "roughnessFactor": 0.25}},
        ],
        "buffers": [{"byteLength": len(buffer),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(buffer).decode()}],
        "bufferViews": views,
        "accessors": accessors,
    }
    with open(path, "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")


def main():
    os.makedirs(TEXTURES, exist_ok=True)
    write_png(os.path.join(TEXTURES, "cycles-checker.png"), 128, 128, 3, checker)
    write_png(os.path.join(TEXTURES, "cycles-domes.png"), 128, 128, 3, domes)
    write_png(os.path.join(TEXTURES, "cycles-mask.png"), 64, 64, 1, mask)
    write_hdr(os.path.join(TEXTURES, "cycles-sky.hdr"), 256, 128, sky)
    write_gltf(os.path.join(SCENES, "cycles-metal.gltf"))


main()
