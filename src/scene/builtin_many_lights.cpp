// Scenes of many small emitters, for the light tree (light/light_tree.h) and its tests and
// measurements (bench/README.md, Light selection):
//   many-lights          a 4 x 3 x 12 m hall lit by 96 ceiling lamps of 3 x 3 squares each
//                        and a tessellated lamp sphere at the far end: 2688 emitting triangles
//                        at all distances, half of the sphere's facing away from any point.
//   cornell-tessellated  the Cornell box with its light cut into 64 x 64 squares (8192
//                        emitting triangles): the same emitter, and so the same image, as
//                        `cornell`, with light selection among thousands of lights.
#include <cmath>

#include "scene/builtin_family.h"

namespace rt::builtin {
namespace {

Material diffuse(const char* name, const Spectrum& kd) {
    Material m;
    m.name = name;
    m.kd = kd;
    return m;
}

Material emitter(const char* name, const Spectrum& ke) {
    Material m;
    m.name = name;
    m.ke = ke;
    return m;
}

// The parallelogram o, o + a, o + a + b, o + b: its front is cross(a, b).
void addPanel(Scene& scene, const Vec3& o, const Vec3& a, const Vec3& b, uint32_t material) {
    addQuad(scene, {o, o + a, o + a + b, o + b}, material);
}

// The panel cut into n x n equal parallelograms, each as two triangles.
void addTiledPanel(Scene& scene, const Vec3& o, const Vec3& a, const Vec3& b, int n, uint32_t material) {
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            addPanel(scene, o + (float(i) / n) * a + (float(j) / n) * b, a / float(n), b / float(n), material);
}

// A box's four sides and top, facing out.
void addBlock(Scene& scene, const Vec3& lo, const Vec3& hi, uint32_t material) {
    const Vec3 d = hi - lo;
    const Vec3 dx(d.x, 0, 0), dy(0, d.y, 0), dz(0, 0, d.z);
    addPanel(scene, Vec3(hi.x, lo.y, lo.z), dy, dz, material);
    addPanel(scene, lo, dz, dy, material);
    addPanel(scene, Vec3(lo.x, hi.y, lo.z), dz, dx, material);
    addPanel(scene, Vec3(lo.x, lo.y, hi.z), dx, dy, material);
    addPanel(scene, lo, dy, dx, material);
}

// A sphere of rings x segments latitude-longitude cells, facing out (one triangle per
// cell at the poles, so none is degenerate).
void addTessellatedSphere(Scene& scene, const Vec3& c, float r, int rings, int segments, uint32_t material) {
    auto point = [&](int i, int j) {
        const float theta = kPi * float(i) / float(rings), phi = 2.0f * kPi * float(j % segments) / float(segments);
        return c + r * Vec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
    };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const Vec3 p00 = point(i, j), p01 = point(i, j + 1), p10 = point(i + 1, j), p11 = point(i + 1, j + 1);
            // phi turns from +x toward +z, theta from +y down: (p00, p01, p11) faces out.
            if (i > 0) {
                const Vec3 t[3] = {p00, p01, p11};
                const uint32_t v = addPoints(scene, t, 3);
                addTriangle(scene, v, v + 1, v + 2, material);
            }
            if (i < rings - 1) {
                const Vec3 t[3] = {p00, p11, p10};
                const uint32_t v = addPoints(scene, t, 3);
                addTriangle(scene, v, v + 1, v + 2, material);
            }
        }
}

void buildHall(Scene& scene) {
    scene.name = "many-lights";
    const uint32_t white = scene.addMaterial(diffuse("white", Spectrum(0.7f)));
    const uint32_t floor = scene.addMaterial(diffuse("floor", Spectrum(0.45f, 0.4f, 0.35f)));
    const uint32_t red = scene.addMaterial(diffuse("red", Spectrum(0.6f, 0.15f, 0.12f)));
    const uint32_t green = scene.addMaterial(diffuse("green", Spectrum(0.15f, 0.45f, 0.2f)));
    const uint32_t warm = scene.addMaterial(emitter("warm lamp", Spectrum(12.0f, 9.0f, 6.0f)));
    const uint32_t cool = scene.addMaterial(emitter("cool lamp", Spectrum(6.0f, 8.0f, 12.0f)));
    const uint32_t globe = scene.addMaterial(emitter("globe", Spectrum(3.0f, 2.0f, 6.0f)));
    const float X = 4.0f, H = 3.0f, Z = 12.0f;
    addPanel(scene, Vec3(0, 0, 0), Vec3(0, 0, Z), Vec3(X, 0, 0), floor);  // floor, up
    addPanel(scene, Vec3(0, H, 0), Vec3(X, 0, 0), Vec3(0, 0, Z), white);  // ceiling, down
    addPanel(scene, Vec3(0, 0, 0), Vec3(0, H, 0), Vec3(0, 0, Z), red);    // x = 0 wall, +x
    addPanel(scene, Vec3(X, 0, 0), Vec3(0, 0, Z), Vec3(0, H, 0), green);  // x = X wall, -x
    addPanel(scene, Vec3(0, 0, Z), Vec3(0, H, 0), Vec3(X, 0, 0), white);  // far wall, -z
    addPanel(scene, Vec3(0, 0, 0), Vec3(X, 0, 0), Vec3(0, H, 0), white);  // near wall, +z
    // Pillars along both sides and a low block in the middle: shadows between the lamps.
    for (int k = 0; k < 4; ++k) {
        const float z = 2.0f + 2.5f * float(k);
        addBlock(scene, Vec3(0.6f, 0, z), Vec3(0.9f, H, z + 0.3f), white);
        addBlock(scene, Vec3(X - 0.9f, 0, z + 1.2f), Vec3(X - 0.6f, H, z + 1.5f), white);
    }
    addBlock(scene, Vec3(1.5f, 0, 5.0f), Vec3(2.5f, 0.8f, 6.0f), white);
    // 6 x 16 lamps of 0.3 m squares, 1 cm under the ceiling, facing down; 3 x 3 tiles each.
    const float s = 0.3f;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 16; ++j) {
            const Vec3 o(0.35f + 0.6f * float(i) + 0.5f * (0.6f - s) - 0.15f, H - 0.01f, 0.3f + 0.75f * float(j));
            addTiledPanel(scene, o, Vec3(s, 0, 0), Vec3(0, 0, s), 3, (i + j) % 2 ? cool : warm);
        }
    addTessellatedSphere(scene, Vec3(2.0f, 0.6f, 10.5f), 0.4f, 16, 32, globe);

    Camera& cam = scene.camera;
    cam.eye = Vec3(2.0f, 1.6f, 0.4f);
    cam.forward = Vec3(0.0f, -0.12f, 1.0f);
    cam.up = Vec3(0.0f, 1.0f, 0.0f);
    cam.vfovDegrees = 60.0f;
    cam.width = 512;
    cam.height = 512;
    scene.cameraSet = true;
}

bool buildTessellatedCornell(Scene& scene) {
    if (!kCornellFamily.make("cornell", scene)) return false;
    scene.name = "cornell-tessellated";
    // The light's two triangles (the only emitters) go; its rectangle comes back in tiles
    // of the same winding (corners as cornell lists them: facing down).
    uint32_t light = 0;
    Vec3 lo(kInfinity), hi(-kInfinity);
    std::vector<Triangle> kept;
    for (const Triangle& t : scene.triangles) {
        if (!scene.materials[t.material].emits()) {
            kept.push_back(t);
            continue;
        }
        light = t.material;
        for (const uint32_t v : t.v) {
            lo = glm::min(lo, scene.positions[v]);
            hi = glm::max(hi, scene.positions[v]);
        }
    }
    scene.triangles = kept;
    addTiledPanel(scene, Vec3(hi.x, lo.y, lo.z), Vec3(0, 0, hi.z - lo.z), Vec3(lo.x - hi.x, 0, 0), 64, light);
    return true;
}

const std::vector<BuiltinSceneInfo>& scenes() {
    static const std::vector<BuiltinSceneInfo> list = {
        {"many-lights",
         "a 4 x 3 x 12 m hall, diffuse, with pillars; 96 small ceiling lamps (warm and cool, 3 x 3 "
         "tiles each) and a tessellated lamp globe: 2688 emitting triangles; 60-degree pinhole, 512x512"},
        {"cornell-tessellated",
         "cornell with its ceiling light cut into 64 x 64 squares: 8192 emitting triangles, the same "
         "image as cornell"},
    };
    return list;
}

bool make(const std::string& name, Scene& scene) {
    if (name == "many-lights") {
        buildHall(scene);
        return true;
    }
    return name == "cornell-tessellated" && buildTessellatedCornell(scene);
}

}  // namespace

const Family kManyLightsFamily{&scenes, &make};

}  // namespace rt::builtin
