// glTF 2.0 scenes (scene/gltf_loader.h), from tiny files the tests write: the same Scene
// and image as the equivalent OBJ/MTL and .scene files, node transforms against positions
// worked out by hand, the camera, materials, .glb against .gltf, and the errors.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "image_encode.h"
#include "image_ztest.h"
#include "render_harness.h"
#include "scene/input_error.h"
#include "scene/load.h"
#include "scene/scene_fingerprint.h"
#include "scene/texture_shading.h"
#include "scratch_dir.h"

using namespace rt;

namespace {

std::string base64(const std::string& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
        if (i + 2 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 2]));
        out += digits[(v >> 18) & 63];
        out += digits[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? digits[v & 63] : '=';
    }
    return out;
}

template <typename T>
std::string bytesOf(const std::vector<T>& values) {
    return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

// A glTF file under construction: one binary buffer of tightly packed accessors (each in
// its own buffer view) and the JSON arrays as text.
class GltfBuilder {
public:
    int floats(const std::vector<float>& values, const char* type, size_t components) {
        return accessor(view(bytesOf(values)), 0, values.size() / components, 5126, type);
    }
    int indices(const std::vector<uint16_t>& values) {
        return accessor(view(bytesOf(values)), 0, values.size(), 5123, "SCALAR");
    }
    // A buffer view of its own over bytes; stride 0: tightly packed.
    int view(const std::string& bytes, size_t stride = 0) {
        pad();
        views_.push_back(R"({"buffer":0,"byteOffset":)" + std::to_string(bin_.size()) + R"(,"byteLength":)" +
                         std::to_string(bytes.size()) + (stride ? R"(,"byteStride":)" + std::to_string(stride) : "") +
                         "}");
        bin_ += bytes;
        return int(views_.size() - 1);
    }
    int accessor(int view, size_t byteOffset, size_t count, int componentType, const char* type,
                 bool normalized = false) {
        accessors_.push_back(R"({"bufferView":)" + std::to_string(view) + R"(,"byteOffset":)" +
                             std::to_string(byteOffset) + R"(,"componentType":)" + std::to_string(componentType) +
                             R"(,"count":)" + std::to_string(count) + R"(,"type":")" + type + "\"" +
                             (normalized ? R"(,"normalized":true)" : "") + "}");
        return int(accessors_.size() - 1);
    }
    // JSON with the buffer as `bufferUri` (empty: a base64 data: URI; none in a .glb) and
    // the given top-level members (materials, meshes, nodes, scenes, ...).
    std::string json(const std::string& members, const std::string& bufferUri = "", bool glb = false) const {
        std::string buffer = R"({"byteLength":)" + std::to_string(bin_.size());
        if (!glb) buffer += R"(,"uri":")" + (bufferUri.empty() ? "data:application/octet-stream;base64," + base64(bin_) : bufferUri) + "\"";
        buffer += "}";
        return R"({"asset":{"version":"2.0"},"buffers":[)" + buffer + R"(],"bufferViews":[)" + join(views_) +
               R"(],"accessors":[)" + join(accessors_) + "]," + members + "}";
    }
    // The binary container: header, JSON chunk (padded with spaces), BIN chunk (zeros).
    std::string glb(const std::string& members) const {
        std::string text = json(members, "", true);
        while (text.size() % 4) text += ' ';
        std::string bin = bin_;
        while (bin.size() % 4) bin += '\0';
        std::string out = "glTF";
        const auto word = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
        word(2);
        word(uint32_t(12 + 8 + text.size() + 8 + bin.size()));
        word(uint32_t(text.size()));
        out += "JSON";
        out += text;
        word(uint32_t(bin.size()));
        out += std::string("BIN\0", 4);
        out += bin;
        return out;
    }
    const std::string& bin() const { return bin_; }

private:
    static std::string join(const std::vector<std::string>& items) {
        std::string out;
        for (const std::string& s : items) out += (out.empty() ? "" : ",") + s;
        return out;
    }
    void pad() {
        while (bin_.size() % 4) bin_ += '\0';
    }
    std::string bin_;
    std::vector<std::string> views_, accessors_;
};

std::string str(int i) { return std::to_string(i); }

// A primitive's JSON from its accessors (-1: absent).
std::string primitive(int position, int normal, int uv, int indices, int material) {
    std::string out = R"({"attributes":{"POSITION":)" + str(position);
    if (normal >= 0) out += R"(,"NORMAL":)" + str(normal);
    if (uv >= 0) out += R"(,"TEXCOORD_0":)" + str(uv);
    out += "}";
    if (indices >= 0) out += R"(,"indices":)" + str(indices);
    if (material >= 0) out += R"(,"material":)" + str(material);
    return out + "}";
}

// The quad of the OBJ/MTL comparison: a textured, cut-out, normal-mapped metallic-roughness surface
// facing -z and an emitter beside it facing -x, as glTF accessors.
struct QuadScene {
    GltfBuilder b;
    std::string members;
};

constexpr const char* kQuadMaterials =
    R"("materials":[{"name":"surface","pbrMetallicRoughness":{"baseColorFactor":[0.8,0.6,0.4,1],)"
    R"("baseColorTexture":{"index":0},"metallicFactor":0.25,"roughnessFactor":0.5},"alphaMode":"MASK",)"
    R"("normalTexture":{"index":0}},)"
    R"({"name":"lamp","pbrMetallicRoughness":{"baseColorFactor":[0,0,0,1],"metallicFactor":0,"roughnessFactor":1},)"
    R"("emissiveFactor":[1,0.5,0.25],"extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":4}}}],)"
    R"("extensionsUsed":["KHR_materials_emissive_strength"],)";

QuadScene quadScene(const std::string& imageJson) {
    QuadScene q;
    GltfBuilder& b = q.b;
    const int sp = b.floats({-1, -1, 0, -1, 1, 0, 1, 1, 0, 1, -1, 0}, "VEC3", 3);
    const int sn = b.floats({0, 0, -1, 0, 0, -1, 0, 0, -1, 0, 0, -1}, "VEC3", 3);
    // The OBJ's vt (0 0), (0 1), (1 1), (1 0) with v turned to glTF's (down from the top).
    const int suv = b.floats({0, 1, 0, 0, 1, 0, 1, 1}, "VEC2", 2);
    const int si = b.indices({0, 1, 2, 0, 2, 3});
    const int lp = b.floats({1.5f, -0.5f, -1, 1.5f, -0.5f, -0.2f, 1.5f, 0.5f, -0.2f, 1.5f, 0.5f, -1}, "VEC3", 3);
    const int ln = b.floats({-1, 0, 0, -1, 0, 0, -1, 0, 0, -1, 0, 0}, "VEC3", 3);
    const int li = b.indices({0, 1, 2, 0, 2, 3});
    q.members = std::string(kQuadMaterials) + R"("textures":[{"source":0}],"images":[)" + imageJson +
                R"(],"meshes":[{"primitives":[)" + primitive(sp, sn, suv, si, 0) + "," + primitive(lp, ln, -1, li, 1) +
                R"(]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0)";
    return q;
}

constexpr const char* kQuadObj =
    "mtllib quad.mtl\n"
    "v -1 -1 0\nv -1 1 0\nv 1 1 0\nv 1 -1 0\n"
    "v 1.5 -0.5 -1\nv 1.5 -0.5 -0.2\nv 1.5 0.5 -0.2\nv 1.5 0.5 -1\n"
    "vn 0 0 -1\nvn 0 0 -1\nvn 0 0 -1\nvn 0 0 -1\nvn -1 0 0\nvn -1 0 0\nvn -1 0 0\nvn -1 0 0\n"
    "vt 0 0\nvt 0 1\nvt 1 1\nvt 1 0\n"
    "usemtl surface\nf 1/1/1 2/2/2 3/3/3\nf 1/1/1 3/3/3 4/4/4\n"
    "usemtl lamp\nf 5//5 6//6 7//7\nf 5//5 7//7 8//8\n";
constexpr const char* kQuadMtl =
    "newmtl surface\nKd 0.8 0.6 0.4\nPm 0.25\nPr 0.5\nmap_Kd tex.png\nmap_d tex.png\nnorm tex.png\n"
    "newmtl lamp\nKd 0 0 0\nPm 0\nPr 1\nKe 4 2 1\n";

// A 2 x 2 RGBA texture with one transparent texel.
std::string texturePng() {
    return test::encode("png", 2, 2, 4, {255, 255, 255, 255, 40, 200, 90, 255, 10, 20, 250, 0, 128, 128, 128, 255});
}

uint64_t fingerprintOf(const Scene& s) {
    Fingerprint fp;
    addToFingerprint(fp, s);
    return fp.value();
}

std::vector<float> image(Scene scene) {
    scene.camera.width = scene.camera.height = 24;
    test::RenderJob job;
    job.spp = 4;
    return test::renderScene(scene, job).film.resolve();
}

bool hasWarning(const std::vector<std::string>& warnings, const std::string& part) {
    for (const std::string& w : warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

void checkNear(const Vec3& got, const Vec3& expected) {
    INFO("got (" << got.x << ", " << got.y << ", " << got.z << "), expected (" << expected.x << ", " << expected.y
                 << ", " << expected.z << ")");
    CHECK(glm::length(got - expected) < 1e-5f);
}

std::string errorOf(const std::string& path) {
    std::vector<std::string> warnings;
    try {
        loadScene(path, warnings);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST_CASE("glTF: a textured, cut-out quad and an emitter are the Scene and image of the same OBJ/MTL") {
    test::ScratchDir dir;
    dir.write("tex.png", texturePng());
    const QuadScene q = quadScene(R"({"uri":"tex.png"})");
    const std::string gltf = dir.write("quad.gltf", q.b.json(q.members));
    dir.write("quad.mtl", kQuadMtl);
    const std::string obj = dir.write("quad.obj", kQuadObj);
    std::vector<std::string> gw, ow;
    const Scene g = loadScene(gltf, gw);
    const Scene o = loadScene(obj, ow);
    CHECK(gw.empty());
    REQUIRE(g.triangles.size() == 4);
    REQUIRE(g.materials.size() == 2);
    CHECK(g.positions == o.positions);
    CHECK(g.uvs == o.uvs);
    CHECK(g.textures.size() == 3);  // the image as colour, alpha and normals, as the OBJ's
    for (size_t t = 0; t < 4; ++t) {
        CAPTURE(t);
        CHECK(g.triangles[t].v == o.triangles[t].v);
        CHECK(g.triangles[t].material == o.triangles[t].material);
        CHECK(g.normalIndices(t) == o.normalIndices(t));
        CHECK(g.hasUvs(t) == o.hasUvs(t));
        if (g.hasUvs(t)) CHECK(g.uvIndices(t) == o.uvIndices(t));
    }
    const Material& surface = g.materials[0];
    CHECK(surface.kd == Spectrum(0.8f, 0.6f, 0.4f));
    CHECK(surface.metallic == 0.25f);
    CHECK(surface.roughness == 0.5f);
    CHECK(surface.textures.kd.present());
    CHECK(surface.textures.alpha.present());
    CHECK(surface.textures.normal.present());
    CHECK(g.materials[1].ke == Spectrum(4.0f, 2.0f, 1.0f));
    CHECK_FALSE(g.materials[1].twoSidedEmission);
    CHECK(fingerprintOf(g) == fingerprintOf(o));
    CHECK(image(g) == image(o));
}

TEST_CASE("glTF: nested TRS, a matrix and a mirroring scale place the vertices as worked out by hand") {
    test::ScratchDir dir;
    GltfBuilder b;
    const int p = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int n = b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
    const float s = std::sqrt(0.5f);
    // Node 0: translate (1, 2, 3), rotate 90 degrees about z, scale 2; its child node 1: a
    // matrix translating by +x (column-major); node 2, another root: scale (-1, 1, 1).
    const std::string members =
        R"("meshes":[{"primitives":[)" + primitive(p, n, -1, -1, -1) +
        R"(]}],"nodes":[{"mesh":0,"translation":[1,2,3],"rotation":[0,0,)" + std::to_string(s) + "," +
        std::to_string(s) +
        R"(],"scale":[2,2,2],"children":[1]},{"mesh":0,"matrix":[1,0,0,0,0,1,0,0,0,0,1,0,1,0,0,1]},)"
        R"({"mesh":0,"scale":[-1,1,1]}],"scenes":[{"nodes":[0,2]}])";
    std::vector<std::string> warnings;
    const Scene scene = loadScene(dir.write("nodes.gltf", b.json(members)), warnings);
    REQUIRE(scene.triangles.size() == 3);
    const auto corner = [&](size_t t, size_t j) { return scene.positions[scene.triangles[t].v[j]]; };
    // x -> 2 (rotated: y), so (1, 0, 0) lands at (1, 4, 3); (0, 1, 0) at (-1, 2, 3).
    checkNear(corner(0, 0), Vec3(1, 2, 3));
    checkNear(corner(0, 1), Vec3(1, 4, 3));
    checkNear(corner(0, 2), Vec3(-1, 2, 3));
    // The child first moves by +x: (1, 0, 0) -> (1, 4, 3), (2, 0, 0) -> (1, 6, 3), (1, 1, 0) -> (-1, 4, 3).
    checkNear(corner(1, 0), Vec3(1, 4, 3));
    checkNear(corner(1, 1), Vec3(1, 6, 3));
    checkNear(corner(1, 2), Vec3(-1, 4, 3));
    // Mirrored in x: the winding is turned back, so the corners come 0, 2, 1.
    checkNear(corner(2, 0), Vec3(0, 0, 0));
    checkNear(corner(2, 1), Vec3(0, 1, 0));
    checkNear(corner(2, 2), Vec3(-1, 0, 0));
    // Every front face still faces its (transformed) normal.
    for (size_t t = 0; t < 3; ++t) {
        const Vec3 ng = glm::cross(corner(t, 1) - corner(t, 0), corner(t, 2) - corner(t, 0));
        const Vec3 normal = unpackNormal(scene.normals[scene.normalIndices(t)[0]]);
        CAPTURE(t);
        CHECK(glm::dot(ng, normal) > 0.0f);
    }
    checkNear(unpackNormal(scene.normals[scene.normalIndices(2)[0]]), Vec3(0, 0, 1));
}

TEST_CASE("glTF: the camera of a node is the .scene camera of the same eye, target and field of view; mesh and instance lines") {
    test::ScratchDir dir;
    const QuadScene q = quadScene(R"({"uri":"tex.png"})");
    dir.write("tex.png", texturePng());
    // At (0.5, 0.3, -4), turned half way round y: looking down +z with +y up.
    const double yfov = 0.6;
    const std::string members = q.members.substr(0, q.members.find(R"("nodes":[)")) +
                                R"("cameras":[{"type":"perspective","perspective":{"yfov":0.6,"znear":0.1,"aspectRatio":1.5}}],)"
                                R"("nodes":[{"mesh":0},{"camera":0,"translation":[0.5,0.3,-4],"rotation":[0,1,0,0]}],)"
                                R"("scenes":[{"nodes":[0,1]}],"scene":0)";
    const std::string gltf = dir.write("cam.gltf", q.b.json(members));
    char fov[64];
    std::snprintf(fov, sizeof fov, "%.17g", yfov * 180.0 / 3.14159265358979323846);
    const std::string sceneFile =
        dir.write("cam.scene", std::string("camera eye 0.5 0.3 -4 target 0.5 0.3 0 fov ") + fov +
                                   "\nfilm 768 512\nmesh cam.gltf\n");
    std::vector<std::string> warnings;
    const Scene g = loadScene(gltf, warnings);
    const Scene s = loadScene(sceneFile, warnings);
    CHECK(g.camera.eye == s.camera.eye);
    CHECK(glm::normalize(g.camera.forward) == glm::normalize(s.camera.forward));
    CHECK(g.camera.up == s.camera.up);
    CHECK(g.camera.vfovDegrees == s.camera.vfovDegrees);
    CHECK(g.camera.width == 768);
    CHECK(g.camera.height == 512);
    CHECK(image(g) == image(s));
    // An instance line reads it too: one prototype with the file's triangles, its images in the scene.
    const Scene inst = loadScene(dir.write("inst.scene", "instance cam.gltf\n"), warnings);
    REQUIRE(inst.prototypes.size() == 1);
    CHECK(inst.prototypes[0]->triangles.size() == 4);
    CHECK(inst.textures.size() == 3);
}

TEST_CASE("glTF: material factors, the default material, emissive strength, textures and alpha modes") {
    test::ScratchDir dir;
    dir.write("tex.png", texturePng());
    GltfBuilder b;
    const int p = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int uv = b.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
    std::string prims;
    for (int m = -1; m < 5; ++m) prims += (prims.empty() ? "" : ",") + primitive(p, -1, uv, -1, m);
    const std::string members =
        R"("materials":[)"
        R"({"pbrMetallicRoughness":{"baseColorFactor":[0.1,0.2,0.3,1],"metallicFactor":0.3,"roughnessFactor":0.7,)"
        R"("metallicRoughnessTexture":{"index":0}},"normalTexture":{"index":0,"scale":0.5},)"
        R"("occlusionTexture":{"index":0}},)"
        R"({"emissiveFactor":[0.5,1,0.25],"doubleSided":true,"emissiveTexture":{"index":0},)"
        R"("extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":10}}},)"
        R"({"pbrMetallicRoughness":{"baseColorTexture":{"index":0}},"alphaMode":"MASK","alphaCutoff":0.3},)"
        R"({"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,0.2]},"alphaMode":"MASK"},)"
        R"({"pbrMetallicRoughness":{"baseColorTexture":{"index":0}},"alphaMode":"BLEND"}],)"
        R"("textures":[{"source":0}],"images":[{"uri":"tex.png"}],)"
        R"("meshes":[{"primitives":[)" + prims + R"(]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])";
    std::vector<std::string> warnings;
    const Scene s = loadScene(dir.write("materials.gltf", b.json(members)), warnings);
    // The fully transparent MASK primitive (material 3) is left out.
    REQUIRE(s.triangles.size() == 5);
    const auto materialOf = [&](size_t t) -> const Material& { return s.materials[s.triangles[t].material]; };
    const Material& fallback = materialOf(0);
    CHECK(fallback.kd == Spectrum(1.0f));
    CHECK(fallback.metallic == 1.0f);
    CHECK(fallback.roughness == 1.0f);
    const Material& factors = materialOf(1);
    CHECK(factors.kd == Spectrum(0.1f, 0.2f, 0.3f));
    CHECK(factors.metallic == 0.3f);
    CHECK(factors.roughness == 0.7f);
    // Its normal map, read as data (the test image's texel (1, 0): 40 200 90, not sRGB).
    CHECK(!factors.textures.kd.present());
    CHECK(!factors.textures.alpha.present());
    REQUIRE(factors.textures.normal.present());
    const Texture& normals = s.textures[factors.textures.normal.texture];
    CHECK(normals.use() == TextureUse::Normal);
    CHECK(normals.texel(0, 1, 0).y == 200.0f * (1.0f / 255.0f));
    // Its metallicRoughnessTexture: one linear RGB image, roughness from G, metalness from B.
    const MaterialTextures& mr = factors.textures;
    REQUIRE((mr.roughness.present() && mr.metallic.present()));
    CHECK(mr.roughness.texture == mr.metallic.texture);
    CHECK(mr.roughness.channel == 1);
    CHECK(mr.metallic.channel == 2);
    CHECK(s.textures[mr.roughness.texture].use() == TextureUse::DataRgb);
    CHECK(s.textures[mr.roughness.texture].texel(0, 1, 0) == Spectrum(40.0f, 200.0f, 90.0f) * (1.0f / 255.0f));
    const Material& lamp = materialOf(2);
    CHECK(lamp.ke == Spectrum(5.0f, 10.0f, 2.5f));
    CHECK(lamp.twoSidedEmission);
    REQUIRE(lamp.textures.ke.present());
    const Texture& emission = s.textures[lamp.textures.ke.texture];
    CHECK(emission.use() == TextureUse::Colour);
    CHECK(emission.texel(0, 0, 0) == Spectrum(1.0f));  // sRGB 255: 1
    const Material& cutOut = materialOf(3);
    REQUIRE(cutOut.textures.alpha.present());
    const Texture& alpha = s.textures[cutOut.textures.alpha.texture];
    CHECK(alpha.use() == TextureUse::Alpha);
    CHECK(alpha.texel(0, 0, 1).x == 0.0f);  // the transparent texel, bottom left
    CHECK(alpha.texel(0, 1, 0).x == 1.0f);
    CHECK(cutOut.textures.kd.texture == lamp.textures.ke.texture);  // one image per file and use
    CHECK(materialOf(4).textures.alpha.present());  // BLEND read as MASK
    // The uvs of (0, 0), (1, 0), (0, 1) with v turned up.
    CHECK(s.uvs[s.uvIndices(3)[1]] == Vec2(1.0f, 1.0f));
    CHECK(s.uvs[s.uvIndices(3)[2]] == Vec2(0.0f, 0.0f));
    CHECK(!hasWarning(warnings, "metallicRoughnessTexture"));
    CHECK(factors.textures.normalScale == 0.5f);  // the file's scale (tests/normal_map_test.cpp: its effect)
    CHECK(materialOf(2).textures.normalScale == 1.0f);
    CHECK(!hasWarning(warnings, "normalTexture"));
    for (const char* w : {"occlusionTexture is not supported", "alphaCutoff 0.3 is not supported",
                          "alphaMode BLEND is not supported", "constant alpha below 0.5 are all cut out"})
        CHECK_MESSAGE(hasWarning(warnings, w), w);
}

namespace {

// A quad facing -z (uvs as given, glTF's), of one material (`material`: its JSON, with
// textures 0 (a white pixel), 1 (the image `image`) and 2 (`pattern.png`)), lit by the quad
// scene's lamp.
std::string litQuad(const test::ScratchDir& dir, const std::string& name, const std::vector<float>& uvs,
                    const std::string& material) {
    GltfBuilder b;
    const int sp = b.floats({-1, -1, 0, -1, 1, 0, 1, 1, 0, 1, -1, 0}, "VEC3", 3);
    const int suv = b.floats(uvs, "VEC2", 2);
    const int si = b.indices({0, 1, 2, 0, 2, 3});
    const int lp = b.floats({1.5f, -0.5f, -1, 1.5f, -0.5f, -0.2f, 1.5f, 0.5f, -0.2f, 1.5f, 0.5f, -1}, "VEC3", 3);
    const int li = b.indices({0, 1, 2, 0, 2, 3});
    dir.write("white.png", test::encode("png", 1, 1, 3, {255, 255, 255}));
    // 4 x 4 texels, each of its own colour.
    std::vector<unsigned char> texels;
    for (int i = 0; i < 16; ++i)
        texels.insert(texels.end(), {uint8_t(16 * i), uint8_t(255 - 12 * i), uint8_t(40 + 9 * i)});
    dir.write("pattern.png", test::encode("png", 4, 4, 3, texels));
    const std::string members =
        R"("materials":[)" + material +
        R"(,{"pbrMetallicRoughness":{"baseColorFactor":[0,0,0,1]},"emissiveFactor":[1,1,1],)"
        R"("extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":4}}}],)"
        R"("textures":[{"source":0},{"source":1},{"source":2}],)"
        R"("images":[{"uri":"white.png"},{"uri":"mr.png"},{"uri":"pattern.png"}],)"
        R"("meshes":[{"primitives":[)" + primitive(sp, -1, suv, si, 0) + "," + primitive(lp, -1, -1, li, 1) +
        R"(]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])";
    return dir.write(name, b.json(members));
}

const std::vector<float> kQuadUvs{0, 1, 0, 0, 1, 0, 1, 1};

}  // namespace

TEST_CASE("glTF: a constant metallicRoughnessTexture renders bit for bit as the factors it multiplies") {
    test::ScratchDir dir;
    // G 128 (roughness), B 64 (metalness), R unused.
    dir.write("mr.png", test::encode("png", 1, 1, 3, {250, 128, 64}));
    std::vector<std::string> warnings;
    const Scene mapped = loadScene(
        litQuad(dir, "mr.gltf", kQuadUvs,
                R"({"pbrMetallicRoughness":{"baseColorFactor":[0.8,0.6,0.4,1],"baseColorTexture":{"index":0},)"
                R"("metallicRoughnessTexture":{"index":1}},"occlusionTexture":{"index":1}})"),
        warnings);
    CHECK(hasWarning(warnings, "mr.gltf: occlusionTexture is not supported (the path tracer finds occlusion itself)"));
    Scene factors = mapped;
    Material& m = factors.materials[factors.triangles[0].material];
    CHECK(m.metallic == 1.0f);  // glTF's default factors
    CHECK(m.roughness == 1.0f);
    m.textures.roughness = m.textures.metallic = TextureRef{};
    m.roughness = 128.0f / 255.0f;
    m.metallic = 64.0f / 255.0f;
    CHECK(image(mapped) == image(factors));
    m.roughness = 64.0f / 255.0f;  // G and B the other way round
    m.metallic = 128.0f / 255.0f;
    CHECK(image(mapped) != image(factors));
}

TEST_CASE("glTF: KHR_texture_transform's offset and scale are the uvs with them baked in") {
    test::ScratchDir dir;
    const std::string material = R"({"pbrMetallicRoughness":{"baseColorTexture":{"index":2)";
    const std::string transform =
        R"(,"extensions":{"KHR_texture_transform":{"offset":[0.25,-0.375],"scale":[2,0.75]}})";
    std::vector<std::string> warnings;
    const Scene moved = loadScene(litQuad(dir, "moved.gltf", kQuadUvs, material + transform + "}}}"), warnings);
    CHECK(warnings.empty());
    std::vector<float> baked = kQuadUvs;
    for (size_t i = 0; i < baked.size(); i += 2) {
        baked[i] = baked[i] * 2.0f + 0.25f;
        baked[i + 1] = baked[i + 1] * 0.75f - 0.375f;
    }
    const Scene reference = loadScene(litQuad(dir, "baked.gltf", baked, material + "}}}"), warnings);
    // Where the map is read, hit by hit: the transformed uv is the baked one.
    const TextureRef& ref = moved.materials[moved.triangles[0].material].textures.kd;
    for (uint32_t t = 0; t < 2; ++t)
        for (const Vec2 b : {Vec2(0.2f, 0.3f), Vec2(0.6f, 0.1f), Vec2(0.05f, 0.9f)}) {
            const Vec2 got = ref.apply(uvAt(moved, t, b.x, b.y)), expected = uvAt(reference, t, b.x, b.y);
            INFO("triangle " << t << ": got (" << got.x << ", " << got.y << "), expected (" << expected.x << ", "
                             << expected.y << ")");
            CHECK(glm::length(got - expected) < 1e-6f);
        }
    Scene small = moved, smallReference = reference;
    small.camera.width = small.camera.height = smallReference.camera.width = smallReference.camera.height = 16;
    test::RenderJob job;
    job.spp = 8;
    test::checkScenesAgree(small, smallReference, job, 11, "KHR_texture_transform against baked uvs");

    // What is not supported is a warning; what is not a number, an error naming the element.
    loadScene(litQuad(dir, "rotated.gltf", kQuadUvs,
                      material + R"(,"extensions":{"KHR_texture_transform":{"rotation":0.5,"texCoord":1}}}}})"),
              warnings);
    CHECK(hasWarning(warnings, "rotated.gltf: KHR_texture_transform rotation is not supported; ignored"));
    CHECK(hasWarning(warnings, "rotated.gltf: KHR_texture_transform texCoord is not supported"));
    const std::string bad = errorOf(
        litQuad(dir, "bad.gltf", kQuadUvs, material + R"(,"extensions":{"KHR_texture_transform":{"offset":[1]}}}}})"));
    CHECK(bad.find("bad.gltf: materials[0].pbrMetallicRoughness.baseColorTexture.extensions.KHR_texture_transform: "
                   "offset must be 2 finite numbers") != std::string::npos);
    const std::string range = errorOf(litQuad(
        dir, "range.gltf", kQuadUvs,
        R"({"pbrMetallicRoughness":{"metallicRoughnessTexture":{"index":7}}})"));
    CHECK(range.find("range.gltf: materials[0].pbrMetallicRoughness.metallicRoughnessTexture: "
                     "texture 7 out of range") != std::string::npos);
}

TEST_CASE("glTF: interleaved attributes (byteStride), normalized unsigned short uvs and byte indices read as floats") {
    test::ScratchDir dir;
    dir.write("tex.png", texturePng());
    const std::string members = R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],)"
                                R"("textures":[{"source":0}],"images":[{"uri":"tex.png"}],)";
    const std::string tail = R"(]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])";
    const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    GltfBuilder plain;
    const int p = plain.floats(positions, "VEC3", 3);
    const int uv = plain.floats({0, 0, 1, 0, 0, 1, 1, 1}, "VEC2", 2);
    const int i = plain.indices({0, 1, 2, 2, 1, 3});
    GltfBuilder packed;
    // Per vertex: x y z as floats, then u v as unsigned shorts (65535 is 1): 16 bytes.
    std::string vertices;
    const uint16_t uvs[] = {0, 0, 65535, 0, 0, 65535, 65535, 65535};
    for (size_t v = 0; v < 4; ++v) {
        vertices += bytesOf(std::vector<float>(positions.begin() + long(3 * v), positions.begin() + long(3 * v + 3)));
        vertices += bytesOf(std::vector<uint16_t>{uvs[2 * v], uvs[2 * v + 1]});
    }
    const int view = packed.view(vertices, 16);
    const int pp = packed.accessor(view, 0, 4, 5126, "VEC3");
    const int puv = packed.accessor(view, 12, 4, 5123, "VEC2", true);
    const int pi = packed.accessor(packed.view(std::string("\0\1\2\2\1\3", 6)), 0, 6, 5121, "SCALAR");
    std::vector<std::string> warnings;
    const Scene a = loadScene(
        dir.write("plain.gltf", plain.json(members + R"("meshes":[{"primitives":[)" + primitive(p, -1, uv, i, 0) + tail)),
        warnings);
    const Scene b = loadScene(dir.write("packed.gltf", packed.json(members + R"("meshes":[{"primitives":[)" +
                                                                   primitive(pp, -1, puv, pi, 0) + tail)),
                              warnings);
    CHECK(warnings.empty());
    REQUIRE(b.triangles.size() == 2);
    CHECK(a.positions == b.positions);
    CHECK(a.uvs == b.uvs);
    CHECK(fingerprintOf(a) == fingerprintOf(b));
    // Integer uvs must be normalized; a stride below the element's size is refused.
    GltfBuilder bad;
    const int badView = bad.view(vertices, 16);
    bad.accessor(badView, 0, 4, 5126, "VEC3");
    bad.accessor(badView, 12, 4, 5123, "VEC2");
    bad.accessor(bad.view(vertices, 8), 0, 4, 5126, "VEC3");
    CHECK(errorOf(dir.write("raw-uv.gltf", bad.json(members + R"("meshes":[{"primitives":[)" +
                                                    primitive(0, -1, 1, -1, 0) + tail))) ==
          dir.file("raw-uv.gltf") +
              ": meshes[0].primitives[0].TEXCOORD_0: accessors[1]: integer texture coordinates must be normalized");
    CHECK(errorOf(dir.write("stride.gltf", bad.json(R"("meshes":[{"primitives":[)" + primitive(2, -1, -1, -1, -1) + tail))) ==
          dir.file("stride.gltf") + ": meshes[0].primitives[0].POSITION: accessors[2]: bufferViews[1]: byteStride 8 "
                                    "must be from the element's size (12) to 252");
}

TEST_CASE("glTF: KHR_lights_punctual point, spot and directional lights at their nodes") {
    test::ScratchDir dir;
    GltfBuilder b;
    const int p = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const std::string s = std::to_string(std::sqrt(0.5));
    const std::string members =
        R"("extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":{"lights":[)"
        R"({"type":"point","color":[1,0.5,0.25],"intensity":8},{"type":"directional","intensity":2},)"
        R"({"type":"spot","intensity":3,"spot":{"outerConeAngle":0.5}}]}},)"
        R"("meshes":[{"primitives":[)" + primitive(p, -1, -1, -1, -1) +
        R"(]}],"nodes":[{"mesh":0,"children":[1,2,3]},)"
        R"({"translation":[1,2,3],"extensions":{"KHR_lights_punctual":{"light":0}}},)"
        R"({"rotation":[)" + s + ",0,0," + s + R"(],"extensions":{"KHR_lights_punctual":{"light":1}}},)"
        R"({"translation":[0,4,0],"extensions":{"KHR_lights_punctual":{"light":2}}}],"scenes":[{"nodes":[0]}])";
    std::vector<std::string> warnings;
    const Scene scene = loadScene(dir.write("lights.gltf", b.json(members)), warnings);
    REQUIRE(scene.pointLights.size() == 2);
    REQUIRE(scene.directionalLights.size() == 1);
    CHECK(scene.pointLights[0].position == Vec3(1, 2, 3));
    CHECK(scene.pointLights[0].intensity == Spectrum(8, 4, 2));
    CHECK(scene.pointLights[1].position == Vec3(0, 4, 0));
    CHECK(scene.pointLights[1].intensity == Spectrum(3));
    // -z turned 90 degrees about +x: +y.
    checkNear(scene.directionalLights[0].direction, Vec3(0, 1, 0));
    CHECK(scene.directionalLights[0].irradiance == Spectrum(2));
    CHECK(hasWarning(warnings, "spot lights are read as point lights"));
    CHECK(errorOf(dir.write("no-light.gltf", b.json(R"("meshes":[{"primitives":[)" + primitive(p, -1, -1, -1, -1) +
                                                    R"(]}],"nodes":[{"mesh":0,"extensions":{"KHR_lights_punctual":)"
                                                    R"({"light":0}}}],"scenes":[{"nodes":[0]}])"))) ==
          dir.file("no-light.gltf") + ": nodes[0]: KHR_lights_punctual light 0 out of range (the file has 0)");
}

TEST_CASE("glTF: a .glb with its image in a buffer view is the Scene of the .gltf with a .bin and a data: URI") {
    test::ScratchDir dir;
    const std::string png = texturePng();
    // The quad's seven accessors take buffer views 0 to 6; the image goes in the next.
    QuadScene fromGlb = quadScene(R"({"bufferView":7,"mimeType":"image/png"})");
    CHECK(fromGlb.b.view(png) == 7);
    const QuadScene fromGltf = quadScene(R"({"uri":"data:image/png;base64,)" + base64(png) + "\"}");
    std::vector<std::string> warnings;
    const Scene glb = loadScene(dir.write("quad.glb", fromGlb.b.glb(fromGlb.members)), warnings);
    dir.write("quad.bin", fromGltf.b.bin());
    const Scene gltf = loadScene(dir.write("quad.gltf", fromGltf.b.json(fromGltf.members, "quad.bin")), warnings);
    CHECK(warnings.empty());
    REQUIRE(glb.textures.size() == 3);
    CHECK(glb.textures[0].texel(0, 1, 0) == gltf.textures[0].texel(0, 1, 0));
    CHECK(fingerprintOf(glb) == fingerprintOf(gltf));
    CHECK(glb.positions == gltf.positions);
    CHECK(image(glb) == image(gltf));
}

TEST_CASE("glTF: bad files fail with one line naming the file and the element") {
    test::ScratchDir dir;
    GltfBuilder b;
    const int p = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int p2 = b.floats({0, 0, 1, 0}, "VEC2", 2);
    const int nan = b.floats({0, 0, 0, 1, std::nanf(""), 0, 0, 1, 0}, "VEC3", 3);
    const int big = b.indices({0, 1, 7});
    const auto file = [&](const std::string& name, const std::string& prim, const std::string& extra = "") {
        return dir.write(name, b.json(R"("meshes":[{"primitives":[)" + prim +
                                      R"(]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])" + extra));
    };
    const auto check = [&](const std::string& path, const std::string& expected) {
        const std::string message = errorOf(path);
        CAPTURE(message);
        CHECK(message.find(expected) != std::string::npos);
        CHECK(message.find('\n') == std::string::npos);
    };
    check(file("accessor.gltf", primitive(9, -1, -1, -1, -1)),
          "accessor.gltf: meshes[0].primitives[0].POSITION: accessor 9 out of range (the file has 4)");
    check(file("vec2.gltf", primitive(p2, -1, -1, -1, -1)),
          "vec2.gltf: meshes[0].primitives[0].POSITION: accessors[1]: type must be VEC3");
    check(file("nan.gltf", primitive(nan, -1, -1, -1, -1)),
          "nan.gltf: meshes[0].primitives[0].POSITION: accessors[2]: element 1 is not finite");
    check(file("index.gltf", primitive(p, -1, -1, big, -1)),
          "index.gltf: meshes[0].primitives[0].indices: accessors[3]: index 7 (element 2) out of range (3 vertices)");
    check(file("material.gltf", primitive(p, -1, -1, -1, 3)),
          "material.gltf: meshes[0].primitives[0]: material 3 out of range (the file has 0)");
    check(file("normal-count.gltf", primitive(p, p2, -1, -1, -1)),
          "normal-count.gltf: meshes[0].primitives[0].NORMAL: accessors[1]: type must be VEC3");
    check(dir.write("missing-bin.gltf", b.json(R"("scenes":[])", "nothere.bin")), "missing-bin.gltf: tinygltf: ");
    check(dir.write("two-parents.gltf", b.json(R"("meshes":[{"primitives":[)" + primitive(p, -1, -1, -1, -1) +
                                               R"(]}],"nodes":[{"children":[2]},{"children":[2]},{"mesh":0}],)"
                                               R"("scenes":[{"nodes":[0,1]}])")),
          "two-parents.gltf: nodes[1]: child 2 already has a parent");
    check(dir.write("self.gltf", b.json(R"("nodes":[{"children":[0]}],"scenes":[{"nodes":[0]}])")),
          "self.gltf: nodes[0]: child 0 already has a parent");
    check(dir.write("singular.gltf", b.json(R"("meshes":[{"primitives":[)" + primitive(p, -1, -1, -1, -1) +
                                            R"(]}],"nodes":[{"mesh":0,"scale":[1,0,1]}],"scenes":[{"nodes":[0]}])")),
          "singular.gltf: nodes[0]: the transform is singular");
    check(file("draco.gltf", primitive(p, -1, -1, -1, -1), R"(,"extensionsRequired":["KHR_draco_mesh_compression"])"),
          "draco.gltf: requires extension KHR_draco_mesh_compression, which is not supported");
    check(file("lines.gltf", R"({"attributes":{"POSITION":0},"mode":1})"), "lines.gltf: no triangles");
    check(dir.write("bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": ["), "bad.gltf: tinygltf: ");
    const std::string glb = b.glb(R"("meshes":[{"primitives":[)" + primitive(p, -1, -1, -1, -1) +
                                  R"(]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])");
    CHECK(errorOf(dir.write("whole.glb", glb)) == "no error");
    check(dir.write("truncated.glb", glb.substr(0, glb.size() - 10)), "truncated.glb: tinygltf: ");
    check(dir.write("header.glb", glb.substr(0, 10)), "header.glb: tinygltf: ");
    check(dir.write("image.gltf", b.json(R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],)"
                                         R"("textures":[{"source":0}],"images":[{"uri":"absent.png"}],)"
                                         R"("meshes":[{"primitives":[)" + primitive(p, -1, -1, -1, 0) +
                                         R"(]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])")),
          "image.gltf: images[0]: ");
}
