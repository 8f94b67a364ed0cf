// Normal maps (norm) and bump maps (bump, map_bump with -bm): the perturbed shading
// normal against the analytic one (a constant tilt, a height ramp, a rotated uv frame),
// renders against the same normal given by vn, a flat map against no map, next-event
// estimation against MIS, the white-sky energy (1 + cos tilt) / 2, instances against mesh
// lines, and missing and damaged maps.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "image_encode.h"
#include "image_ztest.h"
#include "placed_scene.h"
#include "render_harness.h"
#include "scene/input_error.h"
#include "scene/load.h"
#include "scene/obj_loader.h"
#include "scene/surface.h"
#include "scene/texture_shading.h"
#include "scratch_dir.h"

using namespace rt;

namespace {

// A 2 x 2 quad at z = 0 facing +z, uv (0, 0) at (-1, -1) and (1, 1) at (1, 1): 2 world
// units per uv unit. `uv` replaces the vt lines, `extra` goes before the face.
std::string quadObj(const std::string& mtl, const std::string& material, const std::string& uv = "",
                    const std::string& face = "f 1/1 2/2 3/3 4/4\n") {
    return "mtllib " + mtl + "\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n" +
           (uv.empty() ? "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n" : uv) + "usemtl " + material + "\n" + face;
}

// A w x h image of one colour.
std::string solidPng(int w, int h, unsigned char r, unsigned char g, unsigned char b) {
    std::vector<unsigned char> bytes;
    for (int i = 0; i < w * h; ++i) bytes.insert(bytes.end(), {r, g, b});
    return test::encode("png", w, h, 3, bytes);
}

// A grey PFM, w x h, of value f(column) (rows bottom first, as the format stores them).
template <class F>
std::string greyPfm(int w, int h, F f) {
    std::string out = "Pf\n" + std::to_string(w) + " " + std::to_string(h) + "\n-1\n";
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v = f(x);
            out.append(reinterpret_cast<const char*>(&v), sizeof v);
        }
    return out;
}

Scene loadQuad(const std::string& objPath, std::vector<std::string>* warningsOut = nullptr) {
    Scene s;
    std::vector<std::string> warnings;
    loadObj(objPath, s, warnings);
    if (warningsOut) *warningsOut = warnings;
    // Looking down -z at the quad, which fills the view.
    s.camera.eye = Vec3(0.0f, 0.0f, 3.0f);
    s.camera.forward = Vec3(0.0f, 0.0f, -1.0f);
    s.camera.up = Vec3(0.0f, 1.0f, 0.0f);
    s.camera.vfovDegrees = 30.0f;
    s.camera.width = s.camera.height = 16;
    return s;
}

// The shading normal of triangle 0 at barycentrics (b1, b2), its maps read over uvWidth.
Vec3 normalAt(const Scene& s, float b1, float b2, float uvWidth = 0.0f) {
    Hit hit;
    hit.prim = 0;
    hit.u = b1;
    hit.v = b2;
    Ray ray;
    ray.org = s.camera.eye;
    const SurfacePoint sp = surfaceAt(s, ray, hit);
    return perturbedNormal(s, hit, sp, s.materials[sp.material], uvAt(s, hit), uvWidth);
}

void checkNormal(const Vec3& n, const Vec3& expected, float tolerance = 1e-5f) {
    CAPTURE(n.x);
    CAPTURE(n.y);
    CAPTURE(n.z);
    CAPTURE(expected.x);
    CAPTURE(expected.y);
    CAPTURE(expected.z);
    CHECK(glm::length(n - expected) <= tolerance);
}

// The tilted colour of the tests and its tangent-space normal: toward +u and -v.
constexpr unsigned char kTilt[3] = {200, 90, 230};
Vec3 tiltNormal() {
    return glm::normalize(Vec3(2.0f * kTilt[0] / 255.0f - 1.0f, 2.0f * kTilt[1] / 255.0f - 1.0f,
                               2.0f * kTilt[2] / 255.0f - 1.0f));
}

// Sky and a sun from (1, -1, 1.5): brightness that shows which way a normal leans.
void light(Scene& s) {
    s.background = Spectrum(0.3f);
    s.directionalLights.push_back({glm::normalize(Vec3(-1.0f, 1.0f, -1.5f)), Spectrum(2.0f)});
}

test::RenderJob quadJob() {
    test::RenderJob job;
    job.spp = 8;
    job.threads = 2;
    job.edgeSamples = 0;  // off in textured scenes: the same in the untextured one
    return job;
}

}  // namespace

TEST_CASE("normal maps: decoded linear, the tangent frame from dp/du and dp/dv, OpenGL's +Y") {
    test::ScratchDir dir;
    dir.write("tilt.png", solidPng(4, 4, kTilt[0], kTilt[1], kTilt[2]));
    dir.write("m.mtl", "newmtl n\nKd 0.5 0.5 0.5\nnorm tilt.png\n");
    const Scene s = loadQuad(dir.write("q.obj", quadObj("m.mtl", "n")));
    REQUIRE(s.textures.size() == 1);
    CHECK(s.textures[0].use() == TextureUse::Normal);
    CHECK(s.textures[0].channels() == 3);
    CHECK(s.textures[0].texel(0, 0, 0).x == doctest::Approx(200.0 / 255.0));  // not sRGB
    // Tangent +x (u), bitangent +y (v), normal +z: the map's normal as it stands.
    checkNormal(normalAt(s, 0.2f, 0.3f), tiltNormal());
    checkNormal(normalAt(s, 0.7f, 0.1f, 0.3f), tiltNormal());
    // The same quad with u along +y and v along -x: the normal turns with the frame.
    const Scene turned = loadQuad(dir.write(
        "t.obj", quadObj("m.mtl", "n", "vt 0 1\nvt 0 0\nvt 1 0\nvt 1 1\n")));
    const Vec3 t = tiltNormal();
    checkNormal(normalAt(turned, 0.2f, 0.3f), Vec3(-t.y, t.x, t.z));
    // Degenerate uvs (all one point): the normal is not perturbed.
    const Scene degenerate = loadQuad(dir.write(
        "d.obj", quadObj("m.mtl", "n", "vt 0.5 0.5\nvt 0.5 0.5\nvt 0.5 0.5\nvt 0.5 0.5\n")));
    checkNormal(normalAt(degenerate, 0.2f, 0.3f), Vec3(0.0f, 0.0f, 1.0f), 0.0f);
    // A mirrored map (-s -1 1) leans the other way along u.
    dir.write("mirror.mtl", "newmtl n\nKd 0.5 0.5 0.5\nnorm -s -1 1 1 tilt.png\n");
    const Scene mirrored = loadQuad(dir.write("mq.obj", quadObj("mirror.mtl", "n")));
    checkNormal(normalAt(mirrored, 0.2f, 0.3f), Vec3(-t.x, t.y, t.z));
    // glTF's normalTexture.scale s: the map's tangent x and y times s (0: no tilt; -1: tilted the other way).
    Scene scaled = loadQuad(dir.write("s.obj", quadObj("m.mtl", "n")));
    const Vec3 c = Vec3(2.0f * kTilt[0] / 255.0f - 1.0f, 2.0f * kTilt[1] / 255.0f - 1.0f, 2.0f * kTilt[2] / 255.0f - 1.0f);
    for (const float k : {0.5f, 0.0f, -1.0f, 3.0f}) {
        CAPTURE(k);
        scaled.materials[scaled.triangles[0].material].textures.normalScale = k;
        checkNormal(normalAt(scaled, 0.2f, 0.3f), glm::normalize(Vec3(k * c.x, k * c.y, c.z)));
    }
}

TEST_CASE("normal maps: a constant tilt renders as the same normal given by vn; a flat map as none") {
    test::ScratchDir dir;
    dir.write("tilt.png", solidPng(4, 4, kTilt[0], kTilt[1], kTilt[2]));
    dir.write("flat.png", solidPng(4, 4, 128, 128, 255));
    dir.write("m.mtl",
              "newmtl tilted\nKd 0.7 0.7 0.7\nnorm tilt.png\n"
              "newmtl flat\nKd 0.7 0.7 0.7\nnorm flat.png\n"
              "newmtl plain\nKd 0.7 0.7 0.7\n");
    const Vec3 n = tiltNormal();
    char vn[128];
    std::snprintf(vn, sizeof vn, "vn %.9g %.9g %.9g\n", double(n.x), double(n.y), double(n.z));
    Scene mapped = loadQuad(dir.write("a.obj", quadObj("m.mtl", "tilted")));
    Scene given = loadQuad(dir.write("b.obj", quadObj("m.mtl", "plain", std::string("vt 0 0\n") + vn,
                                                      "f 1/1/1 2/1/1 3/1/1 4/1/1\n")));
    Scene flat = loadQuad(dir.write("c.obj", quadObj("m.mtl", "flat")));
    Scene plain = loadQuad(dir.write("d.obj", quadObj("m.mtl", "plain")));
    for (Scene* s : {&mapped, &given, &flat, &plain}) light(*s);
    CHECK(plain.textures.empty());
    test::checkScenesAgree(given, mapped, quadJob(), 77, "a tilted normal map against vn");
    // 128 is 2 * 128 / 255 - 1 = 1/255, not 0: the "flat" map leans 0.3 degrees toward
    // (1, 1), so it agrees with no map per pixel, not bit for bit.
    checkNormal(normalAt(flat, 0.2f, 0.3f), glm::normalize(Vec3(1.0f / 255.0f, 1.0f / 255.0f, 1.0f)));
    test::checkScenesAgree(plain, flat, quadJob(), 78, "a flat normal map against none");
}

TEST_CASE("bump maps: a height ramp h = a u tilts the normal by atan(a bm / world size per uv)") {
    test::ScratchDir dir;
    // h = 0.5 u over 16 x 4 texels (texel centres at (i + 0.5) / 16: bilinear is the ramp
    // inside the half-texel border), -bm 2; the quad spans 2 world units per uv unit.
    const float a = 0.5f, bm = 2.0f, worldPerUv = 2.0f;
    dir.write("ramp.pfm", greyPfm(16, 4, [&](int x) { return a * (x + 0.5f) / 16.0f; }));
    for (const char* key : {"bump", "map_bump", "map_Bump"}) {
        CAPTURE(key);
        dir.write("m.mtl", std::string("newmtl b\nKd 0.5 0.5 0.5\n") + key + " -bm 2 -clamp on ramp.pfm\n");
        const Scene s = loadQuad(dir.write("q.obj", quadObj("m.mtl", "b")));
        REQUIRE(s.materials[0].textures.bump.present());
        CHECK(s.materials[0].textures.bumpMultiplier == bm);
        // Leaning toward -u: n ~ (-a bm, 0, world size), at atan(0.5) = 26.6 degrees.
        const Vec3 expected = glm::normalize(Vec3(-a * bm, 0.0f, worldPerUv));
        // Barycentrics of triangle (1, 2, 3): uv = (b1 + b2, b2) on this quad.
        checkNormal(normalAt(s, 0.2f, 0.3f), expected);           // finest level, a texel apart
        checkNormal(normalAt(s, 0.3f, 0.1f, 0.05f), expected);    // half a 0.05 footprint apart
        checkNormal(normalAt(s, 0.25f, 0.15f, 0.5f), expected);   // a coarser level, still the ramp
        CHECK(std::acos(normalAt(s, 0.2f, 0.3f).z) == doctest::Approx(std::atan(a * bm / worldPerUv)));
    }
    // A constant height perturbs nothing, whatever -bm.
    dir.write("level.pfm", greyPfm(4, 4, [](int) { return 0.75f; }));
    dir.write("l.mtl", "newmtl b\nKd 0.5 0.5 0.5\nbump -bm 10 level.pfm\n");
    checkNormal(normalAt(loadQuad(dir.write("l.obj", quadObj("l.mtl", "b"))), 0.2f, 0.3f), Vec3(0, 0, 1));
}

TEST_CASE("normal maps: next-event estimation and MIS agree; under a white sky a white plane reflects (1 + cos) / 2") {
    test::ScratchDir dir;
    // A normal map of four tilts and a bump ramp on a white plane under a square lamp.
    const std::vector<unsigned char> tilts{200, 90, 230, 60, 128, 220, 128, 230, 200, 150, 100, 240};
    dir.write("n.png", test::encode("png", 2, 2, 3, tilts));
    dir.write("h.pfm", greyPfm(8, 8, [](int x) { return 0.1f * float(x % 4); }));
    dir.write("m.mtl",
              "newmtl ground\nKd 0.8 0.8 0.8\nnorm n.png\nbump -bm 0.5 h.pfm\n"
              "newmtl lamp\nKd 0 0 0\nKe 3 3 3\n");
    Scene s = loadQuad(dir.write("q.obj", quadObj("m.mtl", "ground") +
                                               "v -0.5 -2 2\nv 0.5 -2 2\nv 0.5 -1 2\nv -0.5 -1 2\n"
                                               "usemtl lamp\nf 5 8 7 6\n"));
    s.camera.width = s.camera.height = 12;
    std::vector<Film> byMethod[2];
    const char* methods[2] = {"pt-nee", "pt-mis"};
    for (int m = 0; m < 2; ++m) {
        test::RenderJob job = quadJob();
        job.integrator = methods[m];
        job.seed = 5 + 100 * uint64_t(m);
        byMethod[m] = test::renderBatches(s, job, 16);
    }
    test::checkQuadrantsAgree(test::mergedFilm(byMethod[0]), test::mergedFilm(byMethod[1]), "pt-nee against pt-mis");
    test::checkImagesAgree(test::meanOfBatches(byMethod[0]), test::meanOfBatches(byMethod[1]),
                           "pt-nee against pt-mis, per pixel");
    // Bit for bit across threads and tiles.
    test::RenderJob one = quadJob();
    one.threads = 1;
    test::RenderJob tiled = quadJob();
    tiled.tile = 5;
    CHECK(test::renderScene(s, one).film.rawSums() == test::renderScene(s, tiled).film.rawSums());

    // White furnace: kd 1, one tilt theta, background 1. Directions below the geometric
    // plane are absorbed, so the plane reflects the part of its shading normal's cosine
    // lobe above it, the sky view factor (1 + cos theta) / 2 < 1, on every pixel.
    dir.write("tilt.png", solidPng(2, 2, kTilt[0], kTilt[1], kTilt[2]));
    dir.write("w.mtl", "newmtl white\nKd 1 1 1\nnorm tilt.png\n");
    Scene white = loadQuad(dir.write("w.obj", quadObj("w.mtl", "white")));
    white.background = Spectrum(1.0f);
    const float expected = 0.5f * (1.0f + tiltNormal().z);
    for (const char* method : {"pt-bsdf", "pt-mis", "pt-nee"}) {
        CAPTURE(method);
        test::RenderJob job = quadJob();
        job.integrator = method;
        const std::vector<Film> films = test::renderBatches(white, job, 16);
        test::checkImagesAgree(test::meanOfBatches(films),
                               test::exactImage(white.camera.width, white.camera.height, Spectrum(expected)),
                               std::string(method) + " against (1 + cos) / 2");
    }
}

TEST_CASE("normal-mapped instances: the image of the same meshes placed by mesh lines") {
    test::ScratchDir dir;
    dir.write("tilt.png", test::encode("png", 2, 2, 3, {200, 90, 230, 60, 128, 220, 128, 230, 200, 150, 100, 240}));
    dir.write("h.pfm", greyPfm(8, 8, [](int x) { return 0.05f * float(x); }));
    dir.write("m.mtl",
              "newmtl board\nKd 0.8 0.6 0.4\nnorm tilt.png\n"
              "newmtl bumpy\nKd 0.6 0.6 0.6\nbump -bm 3 h.pfm\n");
    dir.write("board.obj", quadObj("m.mtl", "board"));
    dir.write("bumpy.obj", quadObj("m.mtl", "bumpy"));
    const std::string header = "camera eye 0.2 0.3 4 target 0 0 0 fov 50\nfilm 20 20\nbackground 0.4\n"
                               "material lamp ke 4\nquad -1 3 1  1 3 1  1 3 3  -1 3 3 lamp\n";
    // Turned about axes off the quads' planes, so that their tangents turn too.
    const std::vector<std::string> placements{"board.obj scale 0.8 rotate 1 1 1 40 translate -0.9 0 0",
                                              "board.obj scale 0.7 rotate 0 0 1 90 translate 0.8 0.6 0.5",
                                              "bumpy.obj scale 0.9 rotate 0 0 1 60 translate 0.4 -0.9 0.2"};
    const Scene inst = test::placedScene(dir, "instance", header, placements);
    const Scene flat = test::placedScene(dir, "mesh", header, placements);
    REQUIRE(inst.instances.size() == 3);
    test::checkScenesAgree(flat, inst, quadJob(), 1001, "normal-mapped instances against mesh lines");
}

TEST_CASE("normal and bump maps: missing ones are warnings, damaged ones errors naming the MTL line") {
    test::ScratchDir dir;
    dir.write("bad.png", "not a png");
    dir.write("m.mtl",
              "newmtl lost\nKd 0.5 0.5 0.5\nnorm nowhere.png\nmap_bump gone.png\n"
              "newmtl broken\nKd 0.5 0.5 0.5\nnorm bad.png\n"
              "newmtl broken-bump\nKd 0.5 0.5 0.5\nbump -bm 3 bad.png\n"
              "newmtl kn\nKd 0.5 0.5 0.5\nmap_Kn bad.png\n"
              "newmtl huge-bm\nKd 0.5 0.5 0.5\nbump -bm 1e39 ok.pfm\n");
    dir.write("ok.pfm", greyPfm(2, 2, [](int) { return 0.5f; }));
    std::vector<std::string> warnings;
    const Scene s = loadQuad(dir.write("a.obj", quadObj("m.mtl", "lost")), &warnings);
    CHECK(s.textures.empty());
    CHECK(!s.materials[0].textures.perturbsNormal());
    bool normalWarned = false, bumpWarned = false;
    for (const std::string& w : warnings) {
        normalWarned = normalWarned || w.find("m.mtl:3: norm 'nowhere.png' not found") != std::string::npos;
        bumpWarned = bumpWarned || w.find("m.mtl:4: map_bump 'gone.png' not found") != std::string::npos;
        CHECK(w.find("norm is not supported") == std::string::npos);
        CHECK(w.find("bump is not supported") == std::string::npos);
    }
    CHECK(normalWarned);
    CHECK(bumpWarned);
    // map_Kn (tinyobjloader does not read it) stays a warning.
    std::vector<std::string> knWarnings;
    loadQuad(dir.write("k.obj", quadObj("m.mtl", "kn")), &knWarnings);
    bool knWarned = false;
    for (const std::string& w : knWarnings) knWarned = knWarned || w.find("map_Kn is not supported") != std::string::npos;
    CHECK(knWarned);
    const std::pair<const char*, const char*> damaged[] = {{"broken", "m.mtl:7: norm: "},
                                                           {"broken-bump", "m.mtl:10: bump: "},
                                                           {"huge-bm", "m.mtl:16: -bm is not finite"}};
    for (const auto& [material, where] : damaged) {
        CAPTURE(material);
        std::string error;
        try {
            loadQuad(dir.write("b.obj", quadObj("m.mtl", material)));
        } catch (const InputError& e) {
            error = e.what();
        }
        CHECK(error.find(where) != std::string::npos);
        if (std::strcmp(material, "huge-bm") != 0) CHECK(error.find("bad.png: ") != std::string::npos);
        CHECK(error.find('\n') == std::string::npos);
    }
}

TEST_CASE("normal maps on a mirrored instance: the mirror image of the unmirrored normal") {
    test::ScratchDir dir;
    dir.write("tilt.png", solidPng(2, 2, kTilt[0], kTilt[1], kTilt[2]));
    dir.write("m.mtl", "newmtl board\nKd 0.8 0.8 0.8\nnorm tilt.png\n");
    dir.write("board.obj", quadObj("m.mtl", "board"));
    auto normalOf = [&](const std::string& name, const std::string& placement) {
        std::vector<std::string> warnings;
        const Scene s = loadScene(dir.write(name, "instance board.obj " + placement + "\n"), warnings);
        REQUIRE(s.instances.size() == 1);
        Hit hit;
        hit.prim = 0;
        hit.u = 0.2f;
        hit.v = 0.3f;
        hit.instance = 1;
        const SurfacePoint sp = surfaceAt(s, Ray{}, hit);
        return perturbedNormal(s, hit, sp, s.materials[sp.material], uvAt(s, hit), 0.0f);
    };
    const Vec3 plain = normalOf("a.scene", "rotate 0 0 1 30");
    const Vec3 t = tiltNormal();
    const float c = std::cos(kPi / 6.0f), s = std::sin(kPi / 6.0f);
    checkNormal(plain, Vec3(c * t.x - s * t.y, s * t.x + c * t.y, t.z));  // turned as the quad
    // Mirrored through the origin: every direction reversed.
    checkNormal(normalOf("b.scene", "scale -1 rotate 0 0 1 30"), -plain);
}
