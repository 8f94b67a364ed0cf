// Roughness and metalness maps of OBJ/MTL materials (map_Pr, map_Pm): per hit they
// multiply the constants, so a surface whose map is constant on each half renders bit
// for bit as two materials with those constants; where they are read, the warnings and
// errors of the other maps, and what the kernel must then keep (the diffuse lobe of a
// metal whose map lowers its metalness somewhere). glTF's metallicRoughnessTexture and
// KHR_texture_transform are in gltf_test.cpp.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "image_encode.h"
#include "image_ztest.h"
#include "render_harness.h"
#include "scene/features.h"
#include "scene/input_error.h"
#include "scene/load.h"
#include "scene/texture_shading.h"
#include "scratch_dir.h"

using namespace rt;

namespace {

// A one-channel PFM of w x h texels: `left` where x < w / 2, else `right` (rows bottom first).
std::string halvesPfm(int w, int h, float left, float right) {
    std::string out = "Pf\n" + std::to_string(w) + " " + std::to_string(h) + "\n-1\n";
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v = x < w / 2 ? left : right;
            out.append(reinterpret_cast<const char*>(&v), sizeof v);
        }
    return out;
}

// Two quads facing -z side by side (x in [-1, 0] and [0, 1]) of material "surface", their
// uvs inside the left (u in [0.1, 0.4]) and the right half (u in [0.6, 0.9]) of its maps,
// under a lamp at y = 1.5 facing down, seen from z = -3.
constexpr const char* kHalvesObj =
    "mtllib m.mtl\n"
    "v -1 -1 0\nv -1 1 0\nv 0 1 0\nv 0 -1 0\nv 0 -1 0\nv 0 1 0\nv 1 1 0\nv 1 -1 0\n"
    "v -1 1.5 -1.5\nv 1 1.5 -1.5\nv 1 1.5 -0.5\nv -1 1.5 -0.5\n"
    "vt 0.1 0.1\nvt 0.1 0.9\nvt 0.4 0.9\nvt 0.4 0.1\nvt 0.6 0.1\nvt 0.6 0.9\nvt 0.9 0.9\nvt 0.9 0.1\n"
    "vn 0 0 -1\nvn 0 -1 0\n"
    "usemtl surface\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\nf 5/5/1 6/6/1 7/7/1\nf 5/5/1 7/7/1 8/8/1\n"
    "usemtl lamp\nf 9//2 10//2 11//2\nf 9//2 11//2 12//2\n";

Scene halvesScene(const test::ScratchDir& dir, const std::string& surfaceMtl, std::vector<std::string>& warnings) {
    dir.write("white.png", test::encode("png", 1, 1, 1, {255}));
    dir.write("m.mtl", "newmtl surface\nKd 0.8 0.6 0.4\nmap_Kd white.png\n" + surfaceMtl +
                           "newmtl lamp\nKd 0 0 0\nKe 4 4 4\n");
    Scene s = loadScene(dir.write("halves.obj", kHalvesObj), warnings);
    s.camera.eye = Vec3(0.0f, 0.0f, -3.0f);
    s.camera.forward = Vec3(0.0f, 0.0f, 1.0f);
    s.camera.up = Vec3(0.0f, 1.0f, 0.0f);
    s.camera.vfovDegrees = 45.0f;
    s.camera.width = s.camera.height = 24;
    return s;
}

Scene halvesScene(const test::ScratchDir& dir, const std::string& surfaceMtl) {
    std::vector<std::string> warnings;
    return halvesScene(dir, surfaceMtl, warnings);
}

// s with the surface's roughness and metallic maps replaced by constants: (roughness,
// metallic) = left on the left quad, right on the right one (a material of its own).
Scene asConstants(Scene s, Vec2 left, Vec2 right) {
    const uint32_t surface = s.triangles[0].material;
    Material& m = s.materials[surface];
    m.textures.roughness = m.textures.metallic = TextureRef{};
    Material second = m;
    m.roughness = left.x;
    m.metallic = left.y;
    second.roughness = right.x;
    second.metallic = right.y;
    s.materials.push_back(second);
    for (size_t t = 2; t < 4; ++t) s.triangles[t].material = uint32_t(s.materials.size() - 1);
    return s;
}

std::vector<uint64_t> filmOf(const Scene& s, bool generic = false) {
    test::RenderJob job;
    job.spp = 8;
    job.integratorSettings.forceGeneric = generic;
    return test::renderScene(s, job).film.rawSums();
}

bool hasWarning(const std::vector<std::string>& warnings, const std::string& part) {
    for (const std::string& w : warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("map_Pr, map_Pm: a map constant on each half renders bit for bit as two materials of those constants") {
    test::ScratchDir dir;
    dir.write("rough.pfm", halvesPfm(64, 64, 0.25f, 0.5f));
    dir.write("metal.pfm", halvesPfm(64, 64, 0.5f, 0.125f));
    // Pr and Pm not given: taken as 1, the maps are the values.
    const Scene mapped = halvesScene(dir, "map_Pr rough.pfm\nmap_Pm metal.pfm\n");
    const Material& m = mapped.materials[mapped.triangles[0].material];
    REQUIRE(m.metallicRoughness());
    CHECK(m.roughness == 1.0f);
    CHECK(m.metallic == 1.0f);
    REQUIRE((m.textures.roughness.present() && m.textures.metallic.present()));
    CHECK(mapped.textures[m.textures.roughness.texture].use() == TextureUse::Data);
    const Features f = detectFeatures(mapped, LightSet(mapped));
    CHECK(f.microfacet);
    CHECK(f.textures);
    const std::vector<uint64_t> film = filmOf(mapped);
    CHECK(film == filmOf(asConstants(mapped, Vec2(0.25f, 0.5f), Vec2(0.5f, 0.125f))));
    // Swapped halves differ: the test sees where the map is read.
    CHECK(film != filmOf(asConstants(mapped, Vec2(0.5f, 0.125f), Vec2(0.25f, 0.5f))));
    CHECK(film == filmOf(mapped, true));  // the specialised kernel is the generic one

    // An 8-bit map is data (value / 255, not sRGB), times the constants given; -o moves it.
    std::vector<unsigned char> halves(64, 128);
    std::fill(halves.begin() + 32, halves.end(), 64);
    dir.write("c.png", test::encode("png", 64, 1, 1, halves));
    const Scene grey = halvesScene(dir, "Pr 0.5\nPm 1\nmap_Pr -o 0.5 0 c.png\n");
    const Scene constants =
        asConstants(grey, Vec2(0.5f * (64.0f / 255.0f), 1.0f), Vec2(0.5f * (128.0f / 255.0f), 1.0f));
    CHECK(!grey.materials[grey.triangles[0].material].textures.metallic.present());
    CHECK(grey.materials[grey.triangles[0].material].textures.roughness.offset == Vec2(0.5f, 0.0f));
    // Bilinear weights of equal 8-bit texels may round the value by an ulp: within the noise.
    test::RenderJob job;
    job.spp = 8;
    test::checkScenesAgree(grey, constants, job, 7, "8-bit map_Pr against two constants");
}

TEST_CASE("map_Pr, map_Pm: which materials read them, and the warnings and errors of the other maps") {
    test::ScratchDir dir;
    dir.write("rough.pfm", halvesPfm(2, 2, 0.25f, 0.5f));
    dir.write("bad.png", "not a png");
    {
        // map_Pr alone makes the metallic-roughness model (metallic 0), as Pr does.
        const Scene s = halvesScene(dir, "map_Pr rough.pfm\n");
        const Material& m = s.materials[s.triangles[0].material];
        CHECK(m.metallic == 0.0f);
        CHECK(m.roughness == 1.0f);
        CHECK(m.textures.roughness.present());
    }
    {
        // Rough glass takes map_Pr; map_Pm on glass is a warning, as Pm is.
        std::vector<std::string> warnings;
        const Scene s = halvesScene(dir, "illum 7\nPr 0.5\nmap_Pr rough.pfm\nmap_Pm rough.pfm\n", warnings);
        const Material& m = s.materials[s.triangles[0].material];
        CHECK(m.ior > 0.0f);
        CHECK(m.roughness == 0.5f);
        CHECK(m.textures.roughness.present());
        CHECK(!m.textures.metallic.present());
        CHECK(hasWarning(warnings, "m.mtl:7: map_Pm on material 'surface' is ignored: it is not a metallic-roughness"));
    }
    {
        // -s and -o with two numbers: tinyobjloader's third (w) is not the file name.
        const Scene s = halvesScene(dir, "map_Pr -s 2 3 rough.pfm\nmap_Pm -clamp on -o 0.5 -0.25 rough.pfm\n");
        const MaterialTextures& t = s.materials[s.triangles[0].material].textures;
        REQUIRE((t.roughness.present() && t.metallic.present()));
        CHECK(t.roughness.scale == Vec2(2.0f, 3.0f));
        CHECK(t.metallic.offset == Vec2(0.5f, -0.25f));
        CHECK(t.metallic.clamp);
    }
    {
        // A missing file: a warning naming the line, and the constant.
        std::vector<std::string> warnings;
        const Scene s = halvesScene(dir, "Pr 0.5\nmap_Pr nowhere.png\n", warnings);
        const Material& m = s.materials[s.triangles[0].material];
        CHECK(!m.textures.roughness.present());
        CHECK(m.roughness == 0.5f);
        CHECK(hasWarning(warnings, "m.mtl:5: map_Pr 'nowhere.png' not found"));
    }
    {
        // A damaged one: the error naming the line, the key and the file.
        std::string error;
        try {
            halvesScene(dir, "map_Pm bad.png\n");
        } catch (const InputError& e) {
            error = e.what();
        }
        CHECK(error.find("m.mtl:4: map_Pm: ") != std::string::npos);
        CHECK(error.find("bad.png") != std::string::npos);
    }
    {
        // A full metal keeps its diffuse lobe in the kernel only where a map can lower its metalness.
        const Scene metal = halvesScene(dir, "Pm 1\n");
        CHECK(!detectFeatures(metal, LightSet(metal)).diffuse);
        const Scene mapped = halvesScene(dir, "Pm 1\nmap_Pm rough.pfm\n");
        CHECK(detectFeatures(mapped, LightSet(mapped)).diffuse);
    }
}

TEST_CASE("applyTextures: roughness and metallic maps multiply their constants from their channel, within [0, 1]") {
    Scene s;
    s.textures.emplace_back("rgb", TextureUse::DataRgb, 1, 1, 3, std::vector<float>{0.1f, 0.25f, 0.5f});
    s.textures.emplace_back("bright", TextureUse::Data, 1, 1, 1, std::vector<float>{4.0f});
    Material base;
    base.kd = Spectrum(0.5f);
    base.roughness = 0.5f;
    base.metallic = 1.0f;
    base.textures.roughness.texture = base.textures.metallic.texture = 0;
    base.textures.roughness.channel = 1;
    base.textures.metallic.channel = 2;
    Material out;
    applyTextures(s, base, Vec2(0.3f, 0.7f), 0.0f, 0.0f, out);
    CHECK(out.roughness == 0.125f);
    CHECK(out.metallic == 0.5f);
    base.textures.roughness = TextureRef{};
    base.textures.roughness.texture = 1;
    applyTextures(s, base, Vec2(0.3f, 0.7f), 0.0f, 0.0f, out);
    CHECK(out.roughness == 1.0f);  // 0.5 x 4, kept at 1
}
