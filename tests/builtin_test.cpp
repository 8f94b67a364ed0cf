// Built-in scenes: every name builds, and the geometry, materials, lights and cameras hold the
// numbers of the published Cornell Box Data and of shared/scenes/SMALL-CORNELL.md.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "scene/builtin.h"

using namespace rt;

namespace {

std::string str(const Vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", v.x, v.y, v.z);
    return buf;
}

void checkNear(const Vec3& got, const Vec3& want, double tol) {
    INFO("got ", str(got), ", want ", str(want));
    CHECK(double(glm::length(got - want)) <= tol);
}

Scene build(const std::string& name) {
    Scene scene;
    REQUIRE(makeBuiltinScene(name, scene));
    return scene;
}

Vec3 corner(const Scene& s, const Triangle& t, int i) { return s.positions[t.v[i]]; }
Vec3 crossOf(const Scene& s, const Triangle& t) {
    return glm::cross(corner(s, t, 1) - corner(s, t, 0), corner(s, t, 2) - corner(s, t, 0));
}
Vec3 normalOf(const Scene& s, const Triangle& t) { return glm::normalize(crossOf(s, t)); }
double areaOf(const Scene& s, const Triangle& t) { return 0.5 * double(glm::length(crossOf(s, t))); }
Vec3 centroidOf(const Scene& s, const Triangle& t) {
    return (corner(s, t, 0) + corner(s, t, 1) + corner(s, t, 2)) / 3.0f;
}
const Material& materialOf(const Scene& s, const Triangle& t) { return s.materials[t.material]; }

size_t emitterCount(const Scene& s) {
    size_t n = 0;
    for (const Triangle& t : s.triangles) n += materialOf(s, t).emits() ? 1 : 0;
    return n;
}

// The renderer's basis: right = normalize(cross(forward, upHint)), image x grows to the right.
Vec3 cameraRight(const Camera& c) { return glm::normalize(glm::cross(c.forward, c.up)); }

const char* const kSmallSet[] = {"cornell-sun",          "cornell-mirror-area",  "cornell-point",
                                 "cornell-background",   "cornell-area-diffuse", "cornell-area-spheres"};

bool isGlossy(const std::string& name) { return name != "cornell-area-diffuse"; }
bool hasLightBox(const std::string& name) { return name != "cornell-point"; }
bool lightBoxEmits(const std::string& name) {
    return name == "cornell-mirror-area" || name == "cornell-area-diffuse" || name == "cornell-area-spheres";
}

}  // namespace

TEST_CASE("builtin: every listed scene builds completely, cornell first") {
    const auto& list = builtinScenes();
    REQUIRE(list.size() == 9);
    CHECK(std::string(list[0].name) == "cornell");
    std::set<std::string> names;
    for (const BuiltinSceneInfo& info : list) {
        CAPTURE(info.name);
        CHECK(names.insert(info.name).second);
        CHECK(std::string(info.description).size() > 20);
        const Scene s = build(info.name);
        CHECK(s.name == info.name);
        CHECK(s.cameraSet);
        CHECK(s.camera.width == 512);
        CHECK(s.camera.height == 512);
        CHECK(s.camera.lensRadius == 0.0f);
        CHECK(s.degenerateSkipped == 0);
        for (const Triangle& t : s.triangles) {
            CHECK(t.material < s.materials.size());
            for (uint32_t v : t.v) CHECK(v < s.positions.size());
        }
        CHECK(!s.smoothShaded());
        for (const Sphere& sp : s.spheres) CHECK(sp.material < s.materials.size());
        for (const Material& m : s.materials) {
            CHECK(maxComponent(m.kd + m.ks + m.km) <= 1.0f);
            CHECK(!m.twoSidedEmission);
        }
    }
}

TEST_CASE("builtin: many-lights' lamps face down and its globe's triangles face out") {
    const Scene s = build("many-lights");
    const Vec3 globe(2.0f, 0.6f, 10.5f);
    int lamps = 0, globeTriangles = 0;
    for (const Triangle& t : s.triangles) {
        if (!s.materials[t.material].emits()) continue;
        const Vec3 &a = s.positions[t.v[0]], &b = s.positions[t.v[1]], &c = s.positions[t.v[2]];
        const Vec3 n = glm::cross(b - a, c - a), centre = (a + b + c) / 3.0f;
        if (centre.y > 2.9f) {
            CHECK(n.y < 0.0f);
            ++lamps;
        } else {
            CHECK(glm::dot(n, centre - globe) > 0.0f);
            ++globeTriangles;
        }
    }
    CHECK(lamps == 96 * 18);
    CHECK(globeTriangles == 960);
}

TEST_CASE("builtin: an unknown name returns false and leaves the scene alone") {
    Scene s;
    s.name = "untouched";
    CHECK(!makeBuiltinScene("cornell-nonexistent", s));
    CHECK(!makeBuiltinScene("", s));
    CHECK(s.name == "untouched");
}

TEST_CASE("builtin: a scene replaces everything that was in the output") {
    Scene s = build("cornell-point");
    REQUIRE(makeBuiltinScene("cornell-area-diffuse", s));
    CHECK(s.pointLights.empty());
    CHECK(s.spheres.empty());
    CHECK(s.triangles.size() == 20);
}

TEST_CASE("builtin: primitive counts") {
    struct Count { const char* name; size_t triangles, spheres; };
    const Count counts[] = {
        {"cornell", 32, 0},              // 5 room faces + light + 2 blocks x 5 faces, 2 triangles each
        {"cornell-sun", 20, 2},          {"cornell-mirror-area", 20, 1}, {"cornell-point", 10, 2},
        {"cornell-background", 20, 2},   {"cornell-area-diffuse", 20, 0}, {"cornell-area-spheres", 20, 2},
    };
    for (const Count& c : counts) {
        CAPTURE(c.name);
        const Scene s = build(c.name);
        CHECK(s.triangles.size() == c.triangles);
        CHECK(s.spheres.size() == c.spheres);
    }
}

// ---- the small Cornell set --------------------------------------------------------------

TEST_CASE("builtin small Cornell: box triangles in the documented order, area, normal, material") {
    const Vec3 cb[8] = {{-1.27029f, 1.30455f, -1.28002f},  {1.28975f, 1.30455f, -1.28002f},
                        {1.28975f, 1.30455f, 1.28002f},    {-1.27029f, 1.30455f, 1.28002f},
                        {-1.27029f, -1.25549f, -1.28002f}, {1.28975f, -1.25549f, -1.28002f},
                        {1.28975f, -1.25549f, 1.28002f},   {-1.27029f, -1.25549f, 1.28002f}};
    enum Wall { Floor, Back, Ceiling, Left, Right };
    struct Row { int v[3]; Vec3 normal; Wall wall; };
    const Row rows[] = {
        {{0, 4, 5}, {0, 0, 1}, Floor},   {{5, 1, 0}, {0, 0, 1}, Floor},   {{0, 1, 2}, {0, -1, 0}, Back},
        {{2, 3, 0}, {0, -1, 0}, Back},   {{2, 6, 7}, {0, 0, -1}, Ceiling}, {{7, 3, 2}, {0, 0, -1}, Ceiling},
        {{3, 7, 4}, {1, 0, 0}, Left},    {{4, 0, 3}, {1, 0, 0}, Left},    {{1, 5, 6}, {-1, 0, 0}, Right},
        {{6, 2, 1}, {-1, 0, 0}, Right},
    };
    for (const char* name : kSmallSet) {
        CAPTURE(name);
        const Scene s = build(name);
        REQUIRE(s.triangles.size() >= std::size(rows));
        for (size_t i = 0; i < std::size(rows); ++i) {
            CAPTURE(i);
            const Triangle& t = s.triangles[i];
            for (int k = 0; k < 3; ++k) CHECK(corner(s, t, k) == cb[rows[i].v[k]]);
            CHECK(areaOf(s, t) == doctest::Approx(3.276902).epsilon(1e-5));
            checkNear(normalOf(s, t), rows[i].normal, 1e-6);
            const Material& m = materialOf(s, t);
            CHECK(!m.emits());
            switch (rows[i].wall) {
                case Floor:
                    if (isGlossy(name)) {
                        CHECK(m.kd == Spectrum(0.1f));
                        CHECK(m.ks == Spectrum(0.7f));
                        CHECK(m.ns == 90.0f);
                    } else {
                        CHECK(m.kd == Spectrum(0.803922f));
                        CHECK(m.ks == Spectrum(0.0f));
                    }
                    break;
                case Back:
                    CHECK(m.kd == (isGlossy(name) ? Spectrum(0.156863f, 0.172549f, 0.803922f) : Spectrum(0.803922f)));
                    CHECK(m.ks == Spectrum(0.0f));
                    break;
                case Ceiling: CHECK(m.kd == Spectrum(0.803922f)); break;
                case Left: CHECK(m.kd == Spectrum(0.156863f, 0.803922f, 0.172549f)); break;
                case Right: CHECK(m.kd == Spectrum(0.803922f, 0.152941f, 0.152941f)); break;
            }
            if (rows[i].wall != Floor) CHECK(m.ks == Spectrum(0.0f));
            CHECK(m.km == Spectrum(0.0f));
            CHECK(m.ior < 0.0f);
        }
    }
}

TEST_CASE("builtin small Cornell: the light box, its emitter and its absence") {
    const Vec3 lb[8] = {{-0.25f, 0.25f, 1.26002f},  {0.25f, 0.25f, 1.26002f},  {0.25f, 0.25f, 1.28002f},
                        {-0.25f, 0.25f, 1.28002f},  {-0.25f, -0.25f, 1.26002f}, {0.25f, -0.25f, 1.26002f},
                        {0.25f, -0.25f, 1.28002f},  {-0.25f, -0.25f, 1.28002f}};
    struct Row { int v[3]; Vec3 normal; double area; bool bottom; };
    const Row rows[] = {
        {{0, 2, 1}, {0, 1, 0}, 0.005, false},  {{2, 0, 3}, {0, 1, 0}, 0.005, false},
        {{3, 4, 7}, {-1, 0, 0}, 0.005, false}, {{4, 3, 0}, {-1, 0, 0}, 0.005, false},
        {{1, 6, 5}, {1, 0, 0}, 0.005, false},  {{6, 1, 2}, {1, 0, 0}, 0.005, false},
        {{4, 5, 6}, {0, -1, 0}, 0.005, false}, {{6, 7, 4}, {0, -1, 0}, 0.005, false},
        {{0, 5, 4}, {0, 0, -1}, 0.125, true},  {{5, 0, 1}, {0, 0, -1}, 0.125, true},
    };
    for (const char* name : kSmallSet) {
        CAPTURE(name);
        const Scene s = build(name);
        if (!hasLightBox(name)) {
            CHECK(s.triangles.size() == 10);
            CHECK(emitterCount(s) == 0);
            continue;
        }
        REQUIRE(s.triangles.size() == 10 + std::size(rows));
        for (size_t i = 0; i < std::size(rows); ++i) {
            CAPTURE(i);
            const Triangle& t = s.triangles[10 + i];
            for (int k = 0; k < 3; ++k) CHECK(corner(s, t, k) == lb[rows[i].v[k]]);
            CHECK(areaOf(s, t) == doctest::Approx(rows[i].area).epsilon(1e-4));
            checkNear(normalOf(s, t), rows[i].normal, 1e-6);
            const Material& m = materialOf(s, t);
            if (rows[i].bottom && lightBoxEmits(name)) {
                CHECK(m.ke == Spectrum(25.03329895614464f));
                CHECK(!m.reflects());
            } else {
                CHECK(!m.emits());
                CHECK(m.kd == Spectrum(0.803922f));
            }
        }
        CHECK(emitterCount(s) == (lightBoxEmits(name) ? 2 : 0));
    }
}

TEST_CASE("builtin small Cornell: spheres") {
    const Vec3 large(0.00972998f, 0.02453005f, -0.48002f);
    const Vec3 left(-0.53885001f, 0.02453005f, -0.78002f);
    const Vec3 right(0.55830997f, 0.02453005f, -0.78002f);
    for (const char* name : kSmallSet) {
        CAPTURE(name);
        const Scene s = build(name);
        const std::string n = name;
        if (n == "cornell-area-diffuse") {
            CHECK(s.spheres.empty());
            continue;
        }
        if (n == "cornell-mirror-area") {
            REQUIRE(s.spheres.size() == 1);
            CHECK(s.spheres[0].center == large);
            CHECK(s.spheres[0].radius == 0.8f);
            const Material& m = s.materials[s.spheres[0].material];
            CHECK(m.km == Spectrum(1.0f));
            CHECK(m.ior < 0.0f);
            CHECK(s.spheres[0].center.z - 0.8f == doctest::Approx(-1.28002f));  // touches the floor
            continue;
        }
        REQUIRE(s.spheres.size() == 2);
        CHECK(s.spheres[0].center == left);
        CHECK(s.spheres[1].center == right);
        CHECK(s.spheres[0].radius == 0.5f);
        CHECK(s.spheres[1].radius == 0.5f);
        const Material& mirror = s.materials[s.spheres[0].material];
        const Material& glass = s.materials[s.spheres[1].material];
        CHECK(mirror.km == Spectrum(1.0f));
        CHECK(mirror.ior < 0.0f);
        CHECK(glass.km == Spectrum(1.0f));
        CHECK(glass.ior == 1.6f);
        for (const Material* m : {&mirror, &glass}) {
            CHECK(m->kd == Spectrum(0.0f));
            CHECK(m->ks == Spectrum(0.0f));
            CHECK(!m->emits());
        }
        for (const Sphere& sp : s.spheres) CHECK(sp.center.z - sp.radius == doctest::Approx(-1.28002f));
    }
}

TEST_CASE("builtin small Cornell: sun, point and background lights") {
    for (const char* name : kSmallSet) {
        CAPTURE(name);
        const Scene s = build(name);
        const std::string n = name;
        if (n == "cornell-sun") {
            REQUIRE(s.directionalLights.size() == 1);
            checkNear(s.directionalLights[0].direction, Vec3(-0.485071f, 0.727607f, -0.485071f), 1e-6);
            CHECK(glm::length(s.directionalLights[0].direction) == doctest::Approx(1.0f));
            CHECK(s.directionalLights[0].irradiance == Spectrum(10.0f, 4.0f, 0.0f));
        } else {
            CHECK(s.directionalLights.empty());
        }
        if (n == "cornell-point") {
            REQUIRE(s.pointLights.size() == 1);
            CHECK(s.pointLights[0].position == Vec3(0.0f, -0.5f, 1.0f));
            checkNear(s.pointLights[0].intensity, Spectrum(5.5704226f), 1e-6);
        } else {
            CHECK(s.pointLights.empty());
        }
        if (n == "cornell-background")
            checkNear(s.background, Spectrum(0.529412f, 0.807843f, 0.980392f), 1e-6);
        else
            CHECK(isBlack(s.background));
    }
}

TEST_CASE("builtin small Cornell: camera and its basis in closed form") {
    for (const char* name : kSmallSet) {
        CAPTURE(name);
        const Camera c = build(name).camera;
        CHECK(c.eye == Vec3(-0.0439815f, -4.12529f, 0.222539f));
        CHECK(c.forward == Vec3(0.00688625f, 0.998505f, -0.0542161f));
        CHECK(c.up == Vec3(3.73896e-4f, 0.0542148f, 0.998529f));
        CHECK(c.vfovDegrees == 45.0f);
        const Vec3 forward = glm::normalize(c.forward);
        const Vec3 right = glm::normalize(glm::cross(forward, c.up));
        const Vec3 up = glm::cross(right, forward);
        checkNear(right, Vec3(0.99997622f, -0.00689640f, 0.0f), 1e-6);
        checkNear(up, Vec3(0.00037390f, 0.05421484f, 0.99852922f), 1e-6);
        // The green wall (x < 0) is on the left, the red one on the right.
        CHECK(glm::dot(Vec3(-1.27029f, 0.0f, 0.0f) - c.eye, cameraRight(c)) < 0.0f);
        CHECK(glm::dot(Vec3(1.28975f, 0.0f, 0.0f) - c.eye, cameraRight(c)) > 0.0f);
    }
}

// ---- the classic Cornell box ------------------------------------------------------------

TEST_CASE("builtin cornell: the light") {
    const Scene s = build("cornell");
    CHECK(emitterCount(s) == 2);
    double area = 0.0;
    for (const Triangle& t : s.triangles) {
        const Material& m = materialOf(s, t);
        if (!m.emits()) continue;
        area += areaOf(s, t);
        checkNear(normalOf(s, t), Vec3(0.0f, -1.0f, 0.0f), 1e-6);
        for (int k = 0; k < 3; ++k) CHECK(corner(s, t, k).y == 548.7f);  // just under the ceiling
        CHECK(m.ke == Spectrum(17.0f, 12.0f, 4.0f));
        CHECK(m.kd == Spectrum(0.78f));  // the published light also reflects
    }
    CHECK(area == doctest::Approx(130.0 * 105.0).epsilon(1e-6));
}

TEST_CASE("builtin cornell: room faces face the room, block faces face out") {
    const Scene s = build("cornell");
    struct Block { Vec3 lo, hi, centre; size_t count; };
    // Bounding boxes of the published blocks; centres are the means of their 8 corners.
    Block blocks[] = {{{82, 0, 65}, {290, 165, 272}, {185.5f, 82.5f, 169.0f}, 0},
                      {{265, 0, 247}, {472, 330, 456}, {368.5f, 165.0f, 351.25f}, 0}};
    const Vec3 roomCentre(278.0f, 274.0f, 280.0f);
    size_t roomFaces = 0;
    for (const Triangle& t : s.triangles) {
        const Vec3 n = normalOf(s, t);
        const Vec3 c = centroidOf(s, t);
        Block* owner = nullptr;
        for (Block& b : blocks) {
            bool inside = true;
            for (int k = 0; k < 3; ++k)
                inside = inside && glm::all(glm::greaterThanEqual(corner(s, t, k), b.lo)) &&
                         glm::all(glm::lessThanEqual(corner(s, t, k), b.hi));
            if (inside) owner = &b;
        }
        INFO("triangle centroid ", str(c), " normal ", str(n));
        CHECK(materialOf(s, t).reflects());
        if (owner) {
            ++owner->count;
            CHECK(glm::dot(n, c - owner->centre) > 0.0f);
            CHECK(materialOf(s, t).kd == Spectrum(0.73f));
        } else {
            ++roomFaces;
            CHECK(glm::dot(n, roomCentre - c) > 0.0f);
        }
    }
    CHECK(blocks[0].count == 10);
    CHECK(blocks[1].count == 10);
    CHECK(roomFaces == 12);  // floor, ceiling, back, two side walls, light
}

TEST_CASE("builtin cornell: camera, and the red wall on the left") {
    const Scene s = build("cornell");
    const Camera& c = s.camera;
    CHECK(c.eye == Vec3(278.0f, 273.0f, -800.0f));
    CHECK(c.forward == Vec3(0.0f, 0.0f, 1.0f));
    CHECK(c.up == Vec3(0.0f, 1.0f, 0.0f));
    CHECK(c.vfovDegrees == doctest::Approx(39.3077).epsilon(1e-5));
    CHECK(std::tan(double(c.vfovDegrees) * 3.14159265358979323846 / 360.0) == doctest::Approx(12.5 / 35.0));

    const Spectrum red(0.65f, 0.05f, 0.05f), green(0.12f, 0.45f, 0.15f);
    size_t redCorners = 0, greenCorners = 0;
    for (const Triangle& t : s.triangles) {
        const Spectrum kd = materialOf(s, t).kd;
        for (int k = 0; k < 3; ++k) {
            const float side = glm::dot(corner(s, t, k) - c.eye, cameraRight(c));
            if (kd == red) {
                ++redCorners;
                CHECK(side < 0.0f);  // left half of the image
                CHECK(corner(s, t, k).x > 549.0f);
            } else if (kd == green) {
                ++greenCorners;
                CHECK(side > 0.0f);
                CHECK(corner(s, t, k).x == 0.0f);
            }
        }
    }
    CHECK(redCorners == 6);
    CHECK(greenCorners == 6);
}
