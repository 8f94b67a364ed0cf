// The scene loaders on good input: OBJ geometry and MTL materials, the .scene format
// keyword by keyword, the command-line dispatch and the default camera. (Bad input:
// loader_bad_input_test.cpp.)
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "scene/builtin.h"
#include "scene/input_error.h"
#include "scene/load.h"
#include "scene/obj_loader.h"
#include "scene/scene_file.h"
#include "scene/tokens.h"
#include "render_harness.h"
#include "scratch_dir.h"

namespace rt {
namespace {

using test::ScratchDir;

const Material& materialNamed(const Scene& s, const std::string& name) {
    const auto it = std::find_if(s.materials.begin(), s.materials.end(),
                                 [&](const Material& m) { return m.name == name; });
    REQUIRE_MESSAGE(it != s.materials.end(), "no material " << name);
    return *it;
}

bool anyWarningHas(const std::vector<std::string>& warnings, const std::string& part) {
    return std::any_of(warnings.begin(), warnings.end(),
                       [&](const std::string& w) { return w.find(part) != std::string::npos; });
}

// Exactly these warnings, each found by a part of its text.
template <size_t N>
void checkWarnings(const std::vector<std::string>& warnings, const std::string (&expected)[N]) {
    for (const std::string& e : expected) CHECK_MESSAGE(anyWarningHas(warnings, e), e);
    CHECK(warnings.size() == N);
}

void checkColor(const Spectrum& got, const Spectrum& want) {
    CHECK(got.x == doctest::Approx(want.x));
    CHECK(got.y == doctest::Approx(want.y));
    CHECK(got.z == doctest::Approx(want.z));
}

// A packed vertex normal against the direction it should have: within the packing's bound.
void checkNormal(PackedNormal got, const Vec3& want) {
    const Vec3 n = unpackNormal(got);
    CHECK(glm::length(glm::cross(n, want)) <= kPackedNormalMaxAngle);
    CHECK(glm::dot(n, want) > 0.0f);
}

Vec3 geometricNormal(const Scene& s, const Triangle& t) {
    return glm::normalize(glm::cross(s.positions[t.v[1]] - s.positions[t.v[0]],
                                     s.positions[t.v[2]] - s.positions[t.v[0]]));
}

float totalArea(const Scene& s) {
    float a = 0.0f;
    for (const Triangle& t : s.triangles)
        a += 0.5f * glm::length(glm::cross(s.positions[t.v[1]] - s.positions[t.v[0]],
                                           s.positions[t.v[2]] - s.positions[t.v[0]]));
    return a;
}

const char* const kSquare =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "f 1 2 3 4\n";

}  // namespace

TEST_CASE("tokens: strict, locale-free numbers") {
    const std::pair<const char*, float> good[] = {{"1", 1.0f},   {"-0.5", -0.5f}, {"+4", 4.0f},
                                                  {"2.5e-3", 2.5e-3f}, {".5", 0.5f}, {"7.", 7.0f},
                                                  {"1e-400", 0.0f},    {"-0", 0.0f}, {"3e38", 3e38f}};
    for (const auto& entry : good) {
        const char* const word = entry.first;  // not a structured binding: CAPTURE is a lambda
        CAPTURE(word);
        float x = -99.0f;
        REQUIRE(parseFloat(word, x) == NumberStatus::ok);
        CHECK(x == entry.second);
    }
    for (const char* word : {"", "abc", "0x10", "1.0f", "1,5", "--1", "+-1", "1e", "1 ", "e5", "++1"}) {
        float x = 0.0f;
        CAPTURE(word);
        CHECK(parseFloat(word, x) == NumberStatus::bad);
    }
    float x = 0.0f;
    for (const char* word : {"nan", "-nan", "inf", "-inf", "Infinity", "NAN"})
        CHECK(parseFloat(word, x) == NumberStatus::nonFinite);
    for (const char* word : {"1e39", "-1e39", "1e400", "3.5e38"})
        CHECK(parseFloat(word, x) == NumberStatus::overflow);
    // Beyond double's range too: over it an error, under it zero, wherever long double is
    // no wider than double (armhf, make test-cross).
    using std::string;
    const string ones400 = "1" + string(400, '0'), tiny400 = "0." + string(400, '0') + "1";
    for (const string& word : {string("0.1e400"), string("-00012.5e+400"), string("1e99999999999999999999"), ones400}) {
        CAPTURE(word);
        CHECK(parseFloat(word, x) == NumberStatus::overflow);
    }
    for (const string& word : {string("-1e-400"), string("50e-330"), string(".001e-99999999999999999999"), tiny400}) {
        CAPTURE(word);
        x = 1.0f;
        REQUIRE(parseFloat(word, x) == NumberStatus::ok);
        CHECK((x == 0.0f && std::signbit(x) == (word[0] == '-')));
    }

    long long i = 0;
    CHECK((parseInteger("-12", i) && i == -12));
    CHECK((parseInteger("+7", i) && i == 7));
    for (const char* word : {"", "1.5", "1e3", "12a", "99999999999999999999", "-"})
        CHECK_FALSE(parseInteger(word, i));
}

TEST_CASE("tokens: LF, CRLF and CR line ends, words split at spaces and tabs") {
    LineSplitter lines("a\nb\r\nc\rd\n\ne");
    std::vector<std::string> got;
    std::vector<int> numbers;
    std::string_view line;
    while (lines.next(line)) {
        got.emplace_back(line);
        numbers.push_back(lines.lineNumber());
    }
    CHECK(got == std::vector<std::string>{"a", "b", "c", "d", "", "e"});
    CHECK(numbers == std::vector<int>{1, 2, 3, 4, 5, 6});

    std::vector<std::string_view> words;
    splitWords(" \tv  1\t2 3 ", words);
    CHECK(words == std::vector<std::string_view>{"v", "1", "2", "3"});
}

TEST_CASE("OBJ: negative (relative) indices, missing normals and texture coordinates") {
    ScratchDir dir;
    const std::string obj = dir.write("rel.obj",
                                      "v 0 0 0\nv 1 0 0\nv 1 1 0\n"
                                      "f -3 -2 -1\n"  // the three vertices so far
                                      "v 0 1 0\n"
                                      "vt 0 0\nvt 1 1\n"
                                      "f 1/1 3/2 -1/-2\n"  // -1 is now vertex 4, -2 texcoord 1
                                      "vn 0 0 1\n"
                                      "f 1//1 2//-1 3//1\n");
    Scene s;
    std::vector<std::string> warnings;
    loadObj(obj, s, warnings);
    REQUIRE(s.triangles.size() == 3);
    CHECK(s.positions.size() == 4);
    CHECK(s.triangles[0].v == std::array<uint32_t, 3>{0, 1, 2});
    CHECK(s.triangles[1].v == std::array<uint32_t, 3>{0, 2, 3});
    CHECK(s.normalIndices(0) == kFlatNormals);
    CHECK(s.normalIndices(1) == kFlatNormals);
    CHECK(s.normalIndices(2) == NormalIndices{0, 0, 0});
    REQUIRE(s.normals.size() == 1);
    checkNormal(s.normals[0], Vec3(0, 0, 1));
    CHECK(warnings.empty());
}

TEST_CASE("OBJ: positive indices may refer forward, as in files that list faces first") {
    ScratchDir dir;
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("fwd.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"), s, warnings);
    CHECK(s.triangles.size() == 1);
}

TEST_CASE("OBJ: a face missing normals on some corners is flat-shaded") {
    ScratchDir dir;
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2 3//1\n"), s, warnings);
    REQUIRE(s.triangles.size() == 1);
    CHECK(s.normalIndices(0) == kFlatNormals);
    CHECK(s.normals.empty());  // no face refers to the one normal
}

TEST_CASE("OBJ: a face with a zero vertex normal is shaded with its geometric normal") {
    ScratchDir dir;
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 0\n"
                                  "f 1//1 2//2 3//1\nf 1//1 2//1 3//1\n"),
            s, warnings);
    REQUIRE(s.triangles.size() == 2);
    CHECK(s.normalIndices(0) == kFlatNormals);
    CHECK(s.normalIndices(1) == NormalIndices{0, 0, 0});
}

TEST_CASE("OBJ: transforms move positions and turn normals by the inverse transpose") {
    ScratchDir dir;
    // The plane x + y = 1 with its normal.
    const std::string obj = dir.write("plane.obj", "v 1 0 0\nv 0 1 0\nv 0 1 1\nvn 1 1 0\nf 1//1 2//1 3//1\n");
    Scene s;
    std::vector<std::string> warnings;
    ObjOptions stretch;
    stretch.transform = glm::mat4(1.0f);
    stretch.transform[0][0] = 2.0f;                             // x scaled by 2
    stretch.transform[3] = glm::vec4(10.0f, 0.0f, 0.0f, 1.0f);  // then moved by 10 in x
    loadObj(obj, s, warnings, stretch);
    checkColor(s.positions[0], Vec3(12, 0, 0));
    // The plane is now x/2 + y = 6: normal along (1/2, 1, 0).
    checkNormal(s.normals[0], glm::normalize(Vec3(0.5f, 1.0f, 0.0f)));
    checkNormal(s.normals[0], geometricNormal(s, s.triangles[0]));
}

TEST_CASE("OBJ: a mirroring transform keeps each triangle's front side") {
    ScratchDir dir;
    const std::string obj = dir.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
    Scene s;
    std::vector<std::string> warnings;
    ObjOptions mirror;
    mirror.transform = glm::mat4(1.0f);
    mirror.transform[0][0] = -1.0f;  // x -> -x
    loadObj(obj, s, warnings, mirror);
    REQUIRE(s.triangles.size() == 1);
    checkColor(geometricNormal(s, s.triangles[0]), Vec3(0, 0, 1));
    checkNormal(s.normals[0], Vec3(0, 0, 1));
}

TEST_CASE("OBJ: vertex normals decide the front side; the winding is turned to follow them") {
    ScratchDir dir;
    // Wound to face +z, with normals toward -z, the one direction in which the triangles
    // of the second face agree with their normals.
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("against.obj",
                      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 -1\nvn 0 0 1\n"
                      "f 1//1 2//1 3//1 4//1\n"     // against its normals: turned
                      "f 1//2 2//2 3//2\n"          // with them: kept
                      "f 1 2 4\n"),                 // no normals: the winding decides
            s, warnings);
    REQUIRE(s.triangles.size() == 4);
    for (int i = 0; i < 2; ++i) {
        checkColor(geometricNormal(s, s.triangles[size_t(i)]), Vec3(0, 0, -1));
        for (const uint32_t n : s.normalIndices(uint32_t(i))) checkNormal(s.normals[n], Vec3(0, 0, -1));
    }
    CHECK(s.triangles[2].v == std::array<uint32_t, 3>{0, 1, 2});
    checkColor(geometricNormal(s, s.triangles[3]), Vec3(0, 0, 1));
    CHECK(warnings.size() == 1);
    CHECK(anyWarningHas(warnings, "against.obj: 2 triangles wound against their vertex normals"));
}

TEST_CASE("OBJ: a lamp wound away from the camera, normals toward it, is seen lit") {
    ScratchDir dir;
    dir.write("lamp.mtl", "newmtl lamp\nKd 0 0 0\nKe 2 2 2\n");
    // Wound to face +z; a bare OBJ is framed from -z, where its normals point.
    const std::string obj = dir.write("lamp.obj",
                                      "mtllib lamp.mtl\nusemtl lamp\n"
                                      "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 -1\n"
                                      "f 1//1 2//1 3//1 4//1\n");
    std::vector<std::string> warnings;
    Scene s = loadScene(obj, warnings);
    REQUIRE(s.camera.eye.z < 0.0f);
    s.camera.width = s.camera.height = 8;
    test::RenderJob job;
    job.spp = 4;
    const test::Rendered r = test::renderScene(s, job);
    // Every camera ray in the middle hits the lamp's front: radiance exactly Ke.
    for (int c = 0; c < 3; ++c) CHECK(test::regionMean(r.film, c, 3, 3, 5, 5).mean == doctest::Approx(2.0));
}

TEST_CASE("OBJ: a glass sphere wound inward with outward normals loads as the outward-wound one") {
    ScratchDir dir;
    dir.write("glass.mtl", "newmtl glass\nillum 7\nNi 1.5\n");
    // A UV sphere of triangles, vertex normals outward; inward swaps each face's last two corners.
    const int rings = 6, segments = 8;
    std::string vertices = "mtllib glass.mtl\nusemtl glass\n", outward, inward;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const double theta = kPi * i / rings, phi = 2.0 * kPi * j / segments;
            const std::string p = std::to_string(std::sin(theta) * std::cos(phi)) + " " +
                                  std::to_string(std::cos(theta)) + " " +
                                  std::to_string(std::sin(theta) * std::sin(phi)) + "\n";
            vertices += "v " + p + "vn " + p;
        }
    const auto corner = [&](int i, int j) {
        const std::string k = std::to_string(i * segments + (j % segments) + 1);
        return " " + k + "//" + k;
    };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            // Counter-clockwise seen from outside: (i, j), (i + 1, j + 1), (i + 1, j) ...
            const std::string a = corner(i, j), b = corner(i + 1, j + 1), c = corner(i + 1, j), d = corner(i, j + 1);
            outward += "f" + a + b + c + "\nf" + a + d + b + "\n";
            inward += "f" + a + c + b + "\nf" + a + b + d + "\n";
        }
    Scene out, in;
    std::vector<std::string> outWarnings, inWarnings;
    loadObj(dir.write("outward.obj", vertices + outward), out, outWarnings);
    loadObj(dir.write("inward.obj", vertices + inward), in, inWarnings);
    CHECK(outWarnings.empty());
    REQUIRE(in.triangles.size() == out.triangles.size());
    CHECK(in.triangles.size() + in.degenerateSkipped == size_t(2 * rings * segments));
    CHECK(anyWarningHas(inWarnings, std::to_string(in.triangles.size()) + " triangles wound against"));
    for (size_t t = 0; t < out.triangles.size(); ++t) {
        CAPTURE(t);
        CHECK(in.triangles[t].v == out.triangles[t].v);
        CHECK(in.normalIndices(uint32_t(t)) == out.normalIndices(uint32_t(t)));
        // Front outside: the side glass is entered from.
        const Triangle& tri = out.triangles[t];
        CHECK(glm::dot(geometricNormal(out, tri), out.positions[tri.v[0]] + out.positions[tri.v[1]] +
                                                       out.positions[tri.v[2]]) > 0.0f);
    }
    CHECK(in.positions == out.positions);
    CHECK(in.normals == out.normals);
    CHECK(materialNamed(in, "glass").ior == doctest::Approx(1.5f));
}

TEST_CASE("OBJ: several meshes append to one scene") {
    ScratchDir dir;
    dir.write("a.mtl", "newmtl red\nKd 0.8 0 0\n");
    const std::string a = dir.write("a.obj", std::string("mtllib a.mtl\nusemtl red\n") + kSquare);
    const std::string b = dir.write("b.obj", "v 0 0 5\nv 1 0 5\nv 0 1 5\nf 1 2 3\n");
    Scene s;
    std::vector<std::string> warnings;
    loadObj(a, s, warnings);
    loadObj(b, s, warnings);
    REQUIRE(s.triangles.size() == 3);
    CHECK(s.positions.size() == 7);
    CHECK(s.triangles[2].v == std::array<uint32_t, 3>{4, 5, 6});
    CHECK(s.materials[s.triangles[0].material].name == "red");
    CHECK(s.materials[s.triangles[2].material].name == "default-grey");
}

TEST_CASE("OBJ: a UTF-8 BOM and CRLF, lone-CR and tab-separated lines load like plain LF") {
    ScratchDir dir;
    dir.write("crlf.mtl", "\xEF\xBB\xBFnewmtl m\r\nKd 0.1 0.2 0.3\r\n");
    const std::string variants[] = {
        "\xEF\xBB\xBFmtllib crlf.mtl\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\nusemtl m\r\nf 1 2 3 4\r\n",
        "mtllib crlf.mtl\rv 0 0 0\rv 1 0 0\rv 1 1 0\rv 0 1 0\rusemtl m\rf 1 2 3 4",
        "mtllib crlf.mtl\nv\t0 0\t0\n  v 1 0 0\nv 1 1 0 \nv 0 1 0\nusemtl m\nf\t1 2 3  4\n",
    };
    for (const std::string& text : variants) {
        Scene s;
        std::vector<std::string> warnings;
        loadObj(dir.write("v.obj", text), s, warnings);
        CHECK(warnings.empty());
        REQUIRE(s.triangles.size() == 2);
        CHECK(totalArea(s) == doctest::Approx(1.0f));
        checkColor(materialNamed(s, "m").kd, Vec3(0.1f, 0.2f, 0.3f));
    }
}

TEST_CASE("OBJ: concave and very large faces are triangulated in full") {
    ScratchDir dir;
    // An L, and a 300-vertex star (tinyobjloader keeps face sizes modulo 256).
    std::string text = "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n";
    std::string face = "f";
    double starArea = 0.0;
    const int n = 300;
    for (int i = 0; i < n; ++i) {
        const double a0 = 2.0 * double(kPi) * i / n, a1 = 2.0 * double(kPi) * (i + 1) / n;
        const double r0 = (i % 2) ? 0.5 : 1.0, r1 = (i % 2) ? 1.0 : 0.5;
        starArea += 0.5 * r0 * r1 * std::sin(a1 - a0);
        text += "v " + std::to_string(r0 * std::cos(a0)) + " 5 " + std::to_string(r0 * std::sin(a0)) + "\n";
        face += " " + std::to_string(7 + i);
    }
    text += face + "\n";
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("big.obj", text), s, warnings);
    CHECK(s.triangles.size() == 4 + (n - 2));
    CHECK(s.degenerateSkipped == 0);
    CHECK(totalArea(s) == doctest::Approx(3.0 + starArea).epsilon(1e-4));
}

TEST_CASE("OBJ: degenerate faces are skipped and counted, never a crash") {
    ScratchDir dir;
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("degenerate.obj",
                      "v 0 0 0\nv 1 1 1\nv 2 2 2\nv 3 3 3\n"
                      "f 1 2 3 4\n"   // collinear
                      "f 1 1 1\n"     // one point
                      "f 1 2 2 3\n"), // collinear with a repeated vertex
            s, warnings);
    CHECK(s.triangles.empty());
    CHECK(s.degenerateSkipped == 2 + 1 + 2);
}

TEST_CASE("MTL: every mapping onto kd, Phong ks/ns, mirror km, glass ior, emission ke") {
    ScratchDir dir;
    dir.write("all.mtl",
              "newmtl diffuse\nKd 0.5 0.4 0.3\n"
              "newmtl grey\nKd 0.25\n"
              "newmtl phong\nKd 0.2 0.2 0.2\nKs 0.5 0.5 0.5\nNs 50\n"
              "newmtl emitter\nKd 0 0 0\nKe 10 9 8\n"
              "newmtl mirror\nillum 5\nKd 0 0 0\nKs 0.9 0.8 0.7\n"
              "newmtl mirror-plain\nillum 5\nKd 0 0 0\nKs 0 0 0\n"
              "newmtl glass\nillum 7\nKd 0 0 0\nKs 1 1 1\nNi 1.6\nTf 1 1 1\n"
              "newmtl glass-default\nillum 4\nKd 0 0 0\n"
              "newmtl cutout\nKd 0.5 0.5 0.5\nNi 1.45\nd 0.5\n"  // as Blender writes it: not glass
              "newmtl tr-cutout\nKd 0 0 0\nNi 1.5\nTr 0.3\n"
              "newmtl opaque-tf\nillum 2\nKd 0.5 0.5 0.5\nNi 1.5\nTf 1 1 1\n"
              "newmtl bright\nKd 0.8 0.4 0.2\nKs 0.5 0.5 0.5\n"
              "newmtl alpha\nKd 0.5 0.5 0.5\nd 0.5\n"
              "newmtl textured\nKd 0.5 0.5 0.5\nmap_Kd wood.png\n");
    std::string text = "mtllib all.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (const char* m : {"diffuse", "grey", "phong", "emitter", "mirror", "mirror-plain", "glass",
                          "glass-default", "cutout", "tr-cutout", "opaque-tf", "bright", "alpha", "textured"})
        text += std::string("usemtl ") + m + "\nf 1 2 3\n";
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("all.obj", text), s, warnings);
    REQUIRE(s.materials.size() == 14);

    checkColor(materialNamed(s, "diffuse").kd, Vec3(0.5f, 0.4f, 0.3f));
    CHECK(materialNamed(s, "diffuse").ior < 0.0f);
    checkColor(materialNamed(s, "grey").kd, Vec3(0.25f));
    const Material& phong = materialNamed(s, "phong");
    checkColor(phong.ks, Vec3(0.5f));
    CHECK(phong.ns == 50.0f);
    checkColor(materialNamed(s, "emitter").ke, Vec3(10, 9, 8));
    CHECK(materialNamed(s, "emitter").emits());

    const Material& mirror = materialNamed(s, "mirror");
    checkColor(mirror.km, Vec3(0.9f, 0.8f, 0.7f));
    checkColor(mirror.ks, Vec3(0.0f));
    CHECK(mirror.ior < 0.0f);
    checkColor(materialNamed(s, "mirror-plain").km, Vec3(1.0f));

    const Material& glass = materialNamed(s, "glass");
    CHECK(glass.ior == doctest::Approx(1.6f));
    checkColor(glass.km, Vec3(1.0f));
    checkColor(glass.ks, Vec3(0.0f));  // Ks is the reflection colour in illum 7
    CHECK(materialNamed(s, "glass-default").ior == doctest::Approx(1.5f));
    checkColor(materialNamed(s, "glass-default").km, Vec3(1.0f));
    // Ni with d < 1 (or Tr > 0) is no glass without a transparent illum model.
    for (const char* name : {"cutout", "tr-cutout"}) {
        CAPTURE(name);
        CHECK(materialNamed(s, name).ior < 0.0f);
        checkColor(materialNamed(s, name).km, Vec3(0.0f));
    }
    checkColor(materialNamed(s, "cutout").kd, Vec3(0.5f));
    // Tf 1 1 1 on an opaque material, as some exporters write it, is not glass.
    CHECK(materialNamed(s, "opaque-tf").ior < 0.0f);
    checkColor(materialNamed(s, "opaque-tf").km, Vec3(0.0f));

    // kd + ks = 1.3 in red: scaled by 1/1.3 to sum to 1 there, hue kept.
    const Material& bright = materialNamed(s, "bright");
    checkColor(bright.kd, Vec3(0.8f, 0.4f, 0.2f) / 1.3f);
    checkColor(bright.ks, Vec3(0.5f) / 1.3f);
    CHECK(maxComponent(bright.kd + bright.ks + bright.km) == doctest::Approx(1.0f));
    CHECK(anyWarningHas(warnings, "material 'bright': kd+ks+km reaches 1.3 > 1"));
    for (const char* name : {"alpha", "cutout", "tr-cutout"})
        CHECK(anyWarningHas(warnings, "material '" + std::string(name) + "': partial opacity"));
    // A texture map whose file is missing: the constant colour, with a warning naming the line.
    CHECK(anyWarningHas(warnings, "all.mtl:50: map_Kd 'wood.png' not found"));
    CHECK(warnings.size() == 5);
}

namespace {

// Loads one triangle per material that the MTL text defines (each "newmtl NAME\n").
Scene loadMaterials(ScratchDir& dir, const std::string& mtl, std::vector<std::string>& warnings) {
    dir.write("m.mtl", mtl);
    std::string text = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (size_t at = mtl.find("newmtl "); at != std::string::npos; at = mtl.find("newmtl ", at + 1)) {
        const size_t name = at + 7;
        text += "usemtl " + mtl.substr(name, mtl.find('\n', name) - name) + "\nf 1 2 3\n";
    }
    Scene s;
    loadObj(dir.write("m.obj", text), s, warnings);
    return s;
}

}  // namespace

TEST_CASE("MTL: glass (illum 4, 6, 7, 9) is clear glass: Kd and Tf dropped with a warning") {
    ScratchDir dir;
    std::vector<std::string> warnings;
    // McGuire's CornellBox-Sphere rightSphere, and glass of the other three models.
    const Scene s = loadMaterials(dir,
                                  "newmtl rightSphere\nKa 0 0 0\nKd 0.01 0.01 0.01\nKs 0 0 0\nTf 0.1 0.1 0.1\n"
                                  "Ni 2.5\nillum 7\n"
                                  "newmtl g4\nillum 4\nNi 1.4\n"
                                  "newmtl g6\nillum 6\nNi 1.4\nTf 1 1 1\n"
                                  "newmtl g9\nillum 9\nNi 1.4\nKs 1 1 1\n",
                                  warnings);
    const Material& sphere = materialNamed(s, "rightSphere");
    CHECK(sphere.ior == doctest::Approx(2.5f));
    checkColor(sphere.km, Vec3(1.0f));
    checkColor(sphere.kd, Vec3(0.0f));
    checkColor(sphere.ks, Vec3(0.0f));
    for (const char* name : {"g4", "g6", "g9"}) {
        CAPTURE(name);
        const Material& m = materialNamed(s, name);
        CHECK(m.ior == doctest::Approx(1.4f));
        checkColor(m.km, Vec3(1.0f));
        checkColor(m.kd + m.ks, Vec3(0.0f));
    }
    REQUIRE(warnings.size() == 2);  // white or absent Tf and black Kd are fine
    CHECK(anyWarningHas(warnings, "material 'rightSphere': Kd on glass (illum 7) is dropped"));
    CHECK(anyWarningHas(warnings, "material 'rightSphere': Tf is ignored"));
}

TEST_CASE("MTL: Ks follows the illum model: none under 0 and 1, Phong under 2, mirror under 3") {
    ScratchDir dir;
    std::vector<std::string> warnings;
    const Scene s = loadMaterials(dir,
                                  "newmtl constant\nillum 0\nKd 0.4 0.4 0.4\n"
                                  "newmtl matte\nillum 1\nKd 0.5 0.5 0.5\nKs 0.3 0.3 0.3\nNs 10\n"
                                  "newmtl phong\nillum 2\nKd 0.5 0.5 0.5\nKs 0.3 0.3 0.3\nNs 10\n"
                                  "newmtl no-illum\nKd 0.5 0.5 0.5\nKs 0.3 0.3 0.3\nNs 10\n"
                                  "newmtl reflective\nillum 3\nKd 0.3 0.2 0.1\nKs 0.5 0.5 0.5\n"
                                  "newmtl bright-reflective\nillum 3\nKd 0.8 0.8 0.8\nKs 0.8 0.8 0.8\n",
                                  warnings);
    checkColor(materialNamed(s, "constant").kd, Vec3(0.4f));
    const Material& matte = materialNamed(s, "matte");
    checkColor(matte.kd, Vec3(0.5f));
    checkColor(matte.ks, Vec3(0.0f));
    // Without an illum line a material is illum 2, not tinyobjloader's 0.
    for (const char* name : {"phong", "no-illum"}) {
        CAPTURE(name);
        checkColor(materialNamed(s, name).ks, Vec3(0.3f));
        CHECK(materialNamed(s, name).ns == 10.0f);
    }
    const Material& reflective = materialNamed(s, "reflective");
    checkColor(reflective.kd, Vec3(0.3f, 0.2f, 0.1f));
    checkColor(reflective.km, Vec3(0.5f));
    checkColor(reflective.ks, Vec3(0.0f));
    CHECK(reflective.ior < 0.0f);
    const Material& bright = materialNamed(s, "bright-reflective");  // 1.6: scaled to 1
    checkColor(bright.kd, Vec3(0.5f));
    checkColor(bright.km, Vec3(0.5f));
    REQUIRE(warnings.size() == 2);
    CHECK(anyWarningHas(warnings, "material 'matte': Ks is ignored under illum 1"));
    CHECK(anyWarningHas(warnings, "material 'bright-reflective': kd+ks+km reaches 1.6 > 1"));
}

TEST_CASE("MTL: harmless out-of-range values are warnings naming the line, and the value used") {
    ScratchDir dir;
    std::vector<std::string> warnings;
    const Scene s = loadMaterials(dir,
                                  "newmtl zero-ni\nillum 7\nNi 0\n"              // lines 1-3
                                  "newmtl negative-ni\nKd 0.5 0.5 0.5\nNi -1\n"  // 4-6
                                  "newmtl illum-12\nillum 12\nKs 0.3 0.3 0.3\n"  // 7-9
                                  "newmtl illum-minus\nillum -1\nKs 0.3 0.3 0.3\n"
                                  "newmtl negative-ns\nKs 0.3 0.3 0.3\nNs -5\n"  // 13-15
                                  "newmtl d-2\nKd 0.5 0.5 0.5\nd 2\n"            // 16-18
                                  "newmtl d-minus\nKd 0.5 0.5 0.5\nd -0.5\n"
                                  "newmtl tr-2\nKd 0.5 0.5 0.5\nTr 2\n",         // 22-24
                                  warnings);
    CHECK(materialNamed(s, "zero-ni").ior == doctest::Approx(1.5f));
    checkColor(materialNamed(s, "zero-ni").km, Vec3(1.0f));
    CHECK(materialNamed(s, "negative-ni").ior < 0.0f);
    checkColor(materialNamed(s, "negative-ni").kd, Vec3(0.5f));
    // Out-of-range illum is 2: Phong, Ks kept.
    for (const char* name : {"illum-12", "illum-minus"}) {
        CAPTURE(name);
        checkColor(materialNamed(s, name).ks, Vec3(0.3f));
        CHECK(materialNamed(s, name).ior < 0.0f);
    }
    CHECK(materialNamed(s, "negative-ns").ns == 0.0f);
    for (const char* name : {"d-2", "d-minus", "tr-2"}) checkColor(materialNamed(s, name).kd, Vec3(0.5f));
    const std::string expected[] = {
        "m.mtl:3: Ni 0 is not above 0; ignored",
        "m.mtl:6: Ni -1 is not above 0; ignored",
        "m.mtl:8: illum 12 is not a model (0 to 10); using 2",
        "m.mtl:11: illum -1 is not a model (0 to 10); using 2",
        "m.mtl:15: Ns -5 is negative; using 0",
        "m.mtl:18: d 2 is outside [0, 1]; using 1",
        "m.mtl:21: d -0.5 is outside [0, 1]; using 0",
        "m.mtl:24: Tr 2 is outside [0, 1]; using 1",
        // d 2 is clamped to opaque; d -0.5 to 0 and Tr 2 to 1 (d 0): fully transparent.
        "material 'd-minus': partial opacity",
        "material 'tr-2': partial opacity",
    };
    checkWarnings(warnings, expected);
}

TEST_CASE("MTL: the PBR extension: Pr and Pm give glTF's metallic-roughness; Pr roughens mirror and glass") {
    ScratchDir dir;
    std::vector<std::string> warnings;
    const Scene s = loadMaterials(dir,
                                  "newmtl metal\nKd 0.9 0.6 0.3\nKs 0.5 0.5 0.5\nPm 1\nPr 0.4\n"  // lines 1-5
                                  "newmtl plastic\nKd 0.2 0.4 0.8\nPr 0.5\n"                   // 6-8
                                  "newmtl rough-mirror\nillum 5\nKs 0.8 0.8 0.8\nPr 0.3\n"    // 9-12
                                  "newmtl rough-glass\nillum 7\nNi 1.5\nPr 0.2\n"             // 13-16
                                  "newmtl clamped\nKd 0.5 0.5 0.5\nPr 1.5\nPm -1\n"           // 17-20
                                  "newmtl unsupported\nKd 0.5 0.5 0.5\naniso 0.5\nPc 0\n"     // 21-24
                                  "newmtl classic\nKd 0.5 0.5 0.5\n",                         // 25-26
                                  warnings);
    const Material& metal = materialNamed(s, "metal");
    CHECK(metal.metallic == 1.0f);
    CHECK(metal.roughness == doctest::Approx(0.4f));
    checkColor(metal.kd, Vec3(0.9f, 0.6f, 0.3f));
    CHECK(isBlack(metal.ks));
    CHECK(isBlack(metal.km));
    // Pr alone on a plain material is a glTF dielectric (metallic 0), Kd its base.
    const Material& plastic = materialNamed(s, "plastic");
    CHECK(plastic.metallic == 0.0f);
    CHECK(plastic.roughness == doctest::Approx(0.5f));
    checkColor(plastic.kd, Vec3(0.2f, 0.4f, 0.8f));
    const Material& mirror = materialNamed(s, "rough-mirror");
    CHECK_FALSE(mirror.metallicRoughness());
    checkColor(mirror.km, Vec3(0.8f));
    CHECK(mirror.roughness == doctest::Approx(0.3f));
    const Material& glass = materialNamed(s, "rough-glass");
    CHECK_FALSE(glass.metallicRoughness());
    CHECK(glass.ior == doctest::Approx(1.5f));
    CHECK(glass.roughness == doctest::Approx(0.2f));
    CHECK(glass.microfacet());
    CHECK(materialNamed(s, "clamped").roughness == 1.0f);
    CHECK(materialNamed(s, "clamped").metallic == 0.0f);
    CHECK_FALSE(materialNamed(s, "unsupported").microfacet());
    CHECK_FALSE(materialNamed(s, "classic").microfacet());
    const std::string expected[] = {
        "material 'metal': Ks is ignored by the metallic-roughness model",
        "m.mtl:19: Pr 1.5 is outside [0, 1]; using 1",
        "m.mtl:20: Pm -1 is outside [0, 1]; using 0",
        "m.mtl:23: aniso is not supported",
    };
    checkWarnings(warnings, expected);
}

TEST_CASE("scene file: roughness and metallic") {
    ScratchDir dir;
    std::vector<std::string> warnings;
    const Scene s = loadScene(dir.write("r.scene",
                                        "material gold kd 1 0.8 0.3 metallic 1 roughness 0.3\n"
                                        "material frosted ior 1.5 roughness 0.4\n"
                                        "material brushed km 0.9 roughness 0.2\n"
                                        "material polished km 0.9 roughness 0\n"
                                        "sphere 0 0 0 1 gold\n"),
                              warnings);
    const Material& gold = materialNamed(s, "gold");
    CHECK(gold.metallic == 1.0f);
    CHECK(gold.roughness == doctest::Approx(0.3f));
    CHECK(materialNamed(s, "frosted").roughSpecular());
    checkColor(materialNamed(s, "frosted").km, Vec3(1.0f));
    CHECK(materialNamed(s, "brushed").roughSpecular());
    CHECK_FALSE(materialNamed(s, "polished").microfacet());  // roughness 0 is the smooth mirror
}

TEST_CASE("MTL: a missing library gives a warning and grey diffuse") {
    ScratchDir dir;
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("lost.obj", std::string("mtllib lost.mtl\nusemtl red\n") + kSquare), s, warnings);
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].find("lost.obj: material library 'lost.mtl' not found") != std::string::npos);
    REQUIRE(s.materials.size() == 1);
    checkColor(s.materials[0].kd, Vec3(0.5f));
    CHECK(s.triangles.size() == 2);
}

TEST_CASE("MTL: faces without a material, or with an unknown one, get the grey default") {
    ScratchDir dir;
    dir.write("one.mtl", "newmtl red\nKd 0.8 0 0\n");
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("mixed.obj",
                      "mtllib one.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                      "f 1 2 3\nusemtl red\nf 1 2 3\nusemtl blue\nf 1 2 3\n"),
            s, warnings);
    REQUIRE(s.triangles.size() == 3);
    CHECK(s.materials[s.triangles[0].material].name == "default-grey");
    CHECK(s.materials[s.triangles[1].material].name == "red");
    CHECK(s.triangles[2].material == s.triangles[0].material);
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].find("mixed.obj:8: material 'blue' is in no material library") != std::string::npos);
}

TEST_CASE("OBJ: a material override is used for every face and the MTL is not read") {
    ScratchDir dir;
    Scene s;
    Material gold;
    gold.name = "gold";
    gold.km = Vec3(0.9f, 0.7f, 0.3f);
    ObjOptions options;
    options.material = s.addMaterial(gold);
    std::vector<std::string> warnings;
    loadObj(dir.write("o.obj", std::string("mtllib nowhere.mtl\nusemtl x\n") + kSquare), s, warnings, options);
    CHECK(warnings.empty());
    CHECK(s.materials.size() == 1);
    for (const Triangle& t : s.triangles) CHECK(t.material == *options.material);
}

TEST_CASE("OBJ: unsupported statements are ignored with one warning each") {
    ScratchDir dir;
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("odd.obj",
                      std::string("o thing\ng a b\ns 1\nvp 0.5\nvp 0.2\ncstype bspline\nl 1 2\np 1\n") + kSquare),
            s, warnings);
    CHECK(s.triangles.size() == 2);
    REQUIRE(warnings.size() == 3);
    CHECK(warnings[0].find("odd.obj:4: unsupported statement 'vp' ignored") != std::string::npos);
    CHECK(warnings[1].find("odd.obj:6: unsupported statement 'cstype' ignored") != std::string::npos);
    CHECK(warnings[2].find("odd.obj:7: line and point elements are not rendered") != std::string::npos);
}

TEST_CASE("scene file: every keyword, read back") {
    ScratchDir dir;
    dir.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
    const std::string path = dir.write("all.scene",
                                       "# every statement once\n"
                                       "camera eye 1 2 3 target 1 2 10 up 0 1 0 fov 40 aperture 0.1 focus 5\n"
                                       "film 320 200\n"
                                       "background 0.1 0.2 0.3\n"
                                       "material white kd 0.8\n"
                                       "material shiny kd 0.1 0.2 0.3 ks 0.5 ns 90\n"
                                       "material mirror km 0.9 0.9 0.8\n"
                                       "material glass ior 1.6\n"
                                       "material tinted-glass km 0.5 0.6 0.7 ior 1.4\n"
                                       "material lamp ke 10 10 8 two-sided\n"
                                       "\n"
                                       "mesh tri.obj material shiny scale 2 rotate 0 0 1 90 translate 1 0 0\n"
                                       "sphere 0 1 2 0.5 mirror\n"
                                       "triangle 0 0 0  1 0 0  0 1 0  white\n"
                                       "quad 0 0 1  1 0 1  1 1 1  0 1 1  lamp   # the light\n"
                                       "point-light 0 5 0 intensity 2 3 4\n"
                                       "directional-light 0 -2 0 irradiance 1\n");
    Scene s;
    std::vector<std::string> warnings;
    loadSceneFile(path, s, warnings);
    CHECK(warnings.empty());

    REQUIRE(s.cameraSet);
    checkColor(s.camera.eye, Vec3(1, 2, 3));
    checkColor(s.camera.forward, Vec3(0, 0, 1));
    checkColor(s.camera.up, Vec3(0, 1, 0));
    CHECK(s.camera.vfovDegrees == 40.0f);
    CHECK(s.camera.lensRadius == doctest::Approx(0.1f));
    CHECK(s.camera.focusDistance == 5.0f);
    CHECK(s.camera.width == 320);
    CHECK(s.camera.height == 200);
    checkColor(s.background, Vec3(0.1f, 0.2f, 0.3f));

    REQUIRE(s.materials.size() == 6);
    checkColor(materialNamed(s, "white").kd, Vec3(0.8f));
    const Material& shiny = materialNamed(s, "shiny");
    checkColor(shiny.kd, Vec3(0.1f, 0.2f, 0.3f));
    checkColor(shiny.ks, Vec3(0.5f));
    CHECK(shiny.ns == 90.0f);
    checkColor(materialNamed(s, "mirror").km, Vec3(0.9f, 0.9f, 0.8f));
    CHECK(materialNamed(s, "mirror").ior < 0.0f);
    CHECK(materialNamed(s, "glass").ior == doctest::Approx(1.6f));
    checkColor(materialNamed(s, "glass").km, Vec3(1.0f));  // ior alone: clear glass
    checkColor(materialNamed(s, "tinted-glass").km, Vec3(0.5f, 0.6f, 0.7f));
    checkColor(materialNamed(s, "lamp").ke, Vec3(10, 10, 8));
    CHECK(materialNamed(s, "lamp").twoSidedEmission);
    CHECK_FALSE(materialNamed(s, "white").twoSidedEmission);

    // mesh: scaled by 2, turned 90 degrees about z, moved 1 along x: (1,0,0) -> (1,2,0).
    REQUIRE(s.triangles.size() == 1 + 1 + 2);
    const Triangle& meshTri = s.triangles[0];
    CHECK(s.materials[meshTri.material].name == "shiny");
    checkColor(s.positions[meshTri.v[0]], Vec3(1, 0, 0));
    checkColor(s.positions[meshTri.v[1]], Vec3(1, 2, 0));
    checkColor(s.positions[meshTri.v[2]], Vec3(-1, 0, 0));
    checkNormal(s.normals[s.normalIndices(0)[0]], Vec3(0, 0, 1));

    REQUIRE(s.spheres.size() == 1);
    checkColor(s.spheres[0].center, Vec3(0, 1, 2));
    CHECK(s.spheres[0].radius == 0.5f);
    CHECK(s.materials[s.spheres[0].material].name == "mirror");

    CHECK(s.materials[s.triangles[1].material].name == "white");
    checkColor(geometricNormal(s, s.triangles[1]), Vec3(0, 0, 1));
    for (int i = 2; i < 4; ++i) {
        CHECK(s.materials[s.triangles[size_t(i)].material].name == "lamp");
        checkColor(geometricNormal(s, s.triangles[size_t(i)]), Vec3(0, 0, 1));  // winding: front +z
    }

    REQUIRE(s.pointLights.size() == 1);
    checkColor(s.pointLights[0].position, Vec3(0, 5, 0));
    checkColor(s.pointLights[0].intensity, Vec3(2, 3, 4));
    REQUIRE(s.directionalLights.size() == 1);
    checkColor(s.directionalLights[0].direction, Vec3(0, -1, 0));
    checkColor(s.directionalLights[0].irradiance, Vec3(1));
}

TEST_CASE("scene file: defaults, forward instead of target, BOM and CRLF") {
    ScratchDir dir;
    const std::string path = dir.write("crlf.scene",
                                       "\xEF\xBB\xBF# defaults\r\n"
                                       "camera eye 0 0 -5 forward 0 0 2\r\n"
                                       "\r\n"
                                       "material m kd 0.5\r\n"
                                       "sphere 0 0 0 1 m\r\n");
    Scene s;
    std::vector<std::string> warnings;
    loadSceneFile(path, s, warnings);
    REQUIRE(s.cameraSet);
    checkColor(s.camera.forward, Vec3(0, 0, 1));
    checkColor(s.camera.up, Vec3(0, 1, 0));
    CHECK(s.camera.vfovDegrees == 45.0f);
    CHECK(s.camera.lensRadius == 0.0f);
    CHECK(s.camera.width == 512);
    CHECK(s.spheres.size() == 1);
}

TEST_CASE("scene file: a concave quad is split correctly, a degenerate triangle skipped with a warning") {
    ScratchDir dir;
    const std::string path = dir.write("q.scene",
                                       "material m kd 0.5\n"
                                       "quad 0 0 0  4 2 0  0 4 0  1 2 0  m\n"  // an arrowhead, area 6
                                       "triangle 0 0 0  1 1 1  2 2 2  m\n");
    Scene s;
    std::vector<std::string> warnings;
    loadSceneFile(path, s, warnings);
    CHECK(s.triangles.size() == 2);
    CHECK(totalArea(s) == doctest::Approx(6.0f));
    CHECK(s.degenerateSkipped == 1);
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].find("q.scene:3: degenerate triangle skipped") != std::string::npos);
}

TEST_CASE("loadScene: .scene, .obj (framed), built-in names, unknown names") {
    ScratchDir dir;
    std::vector<std::string> warnings;
    const Scene fromFile = loadScene(dir.write("ball.scene", "material m kd 0.5\nsphere 0 0 0 1 m\n"), warnings);
    CHECK(fromFile.name == "ball");
    CHECK(fromFile.cameraSet);  // framed, as it has no camera line

    const Scene mesh = loadScene(dir.write("Square.OBJ", kSquare), warnings);
    CHECK(mesh.name == "Square");
    CHECK(mesh.cameraSet);
    CHECK(mesh.camera.eye.z < 0.0f);

    REQUIRE_FALSE(builtinScenes().empty());
    const std::string builtinName = builtinScenes().front().name;
    const Scene builtin = loadScene(builtinName, warnings);
    CHECK(builtin.name == builtinName);
    CHECK(builtin.primitiveCount() > 0);

    CHECK_THROWS_WITH_AS(loadScene("no-such-scene", warnings), "unknown scene 'no-such-scene' (see --list-scenes)",
                         InputError);
    CHECK_THROWS_WITH_AS(loadScene(dir.write("mesh.ply", "ply\n"), warnings),
                         doctest::Contains("mesh.ply: unsupported scene file type"), InputError);
    CHECK(warnings.empty());
}

TEST_CASE("frameCamera: the whole bounding box is in view, from -z, up +y") {
    for (const auto& [w, h] : {std::pair{512, 512}, std::pair{800, 200}, std::pair{200, 800}}) {
        Scene s;
        s.camera.width = w;
        s.camera.height = h;
        s.camera.vfovDegrees = 30.0f;
        s.positions = {{-3, 1, 2}, {5, 1, 2}, {5, 4, 9}};
        s.addTriangle(Triangle{{0, 1, 2}});
        s.spheres.push_back(Sphere{{0, -2, 0}, 1.0f, 0});
        frameCamera(s);
        REQUIRE(s.cameraSet);
        checkColor(s.camera.forward, Vec3(0, 0, 1));
        checkColor(s.camera.up, Vec3(0, 1, 0));
        const Vec3 lo(-3, -3, -1), hi(5, 4, 9);
        CHECK(s.camera.eye.z < lo.z);
        const float tanY = std::tan(0.5f * s.camera.vfovDegrees * kPi / 180.0f);
        const float tanX = tanY * float(w) / float(h);
        for (int corner = 0; corner < 8; ++corner) {
            const Vec3 p((corner & 1) ? hi.x : lo.x, (corner & 2) ? hi.y : lo.y, (corner & 4) ? hi.z : lo.z);
            const Vec3 d = p - s.camera.eye;
            CAPTURE(corner);
            CHECK(std::fabs(d.x / d.z) <= tanX * 1.0001f);
            CHECK(std::fabs(d.y / d.z) <= tanY * 1.0001f);
        }
    }
    Scene placed;
    placed.cameraSet = true;
    placed.camera.eye = Vec3(7.0f);
    placed.spheres.push_back(Sphere{{0, 0, 0}, 1.0f, 0});
    frameCamera(placed);
    checkColor(placed.camera.eye, Vec3(7.0f));
}

}  // namespace rt
