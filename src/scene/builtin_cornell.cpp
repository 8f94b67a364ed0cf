// The classic Cornell box: the Cornell Box Data measured by the Cornell University Program
// of Computer Graphics (https://www.graphics.cornell.edu/online/box/data.html), in millimetres.
// Vertices are in the published order; that winding already turns every face's normal into
// the room (walls, light) or out of its block, so no face is reordered.
// Materials are the usual RGB stand-ins for the measured spectra, all diffuse.
#include <cmath>

#include "scene/builtin_family.h"

namespace rt::builtin {
namespace {

constexpr const char* kName = "cornell";

enum CornellMaterial : uint32_t { White, Red, Green, Light, kMaterialCount };

struct Face {
    std::array<Vec3, 4> corners;
    CornellMaterial material;
};

// The published data minus the camera. No front wall. The blocks have no bottom faces.
const Face kFaces[] = {
    // floor
    {{{{552.8f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 559.2f}, {549.6f, 0.0f, 559.2f}}}, White},
    // ceiling
    {{{{556.0f, 548.8f, 0.0f}, {556.0f, 548.8f, 559.2f}, {0.0f, 548.8f, 559.2f}, {0.0f, 548.8f, 0.0f}}}, White},
    // back wall
    {{{{549.6f, 0.0f, 559.2f}, {0.0f, 0.0f, 559.2f}, {0.0f, 548.8f, 559.2f}, {556.0f, 548.8f, 559.2f}}}, White},
    // right wall (x = 0; on the right as seen from the camera)
    {{{{0.0f, 0.0f, 559.2f}, {0.0f, 0.0f, 0.0f}, {0.0f, 548.8f, 0.0f}, {0.0f, 548.8f, 559.2f}}}, Green},
    // left wall (x ~ 550)
    {{{{552.8f, 0.0f, 0.0f}, {549.6f, 0.0f, 559.2f}, {556.0f, 548.8f, 559.2f}, {556.0f, 548.8f, 0.0f}}}, Red},
    // light: published at y = 548.8, coplanar with the ceiling; moved 0.1 mm down so the two
    // surfaces never tie in intersection tests. Faces down.
    {{{{343.0f, 548.7f, 227.0f}, {343.0f, 548.7f, 332.0f}, {213.0f, 548.7f, 332.0f}, {213.0f, 548.7f, 227.0f}}}, Light},
    // short block: top, then four sides
    {{{{130.0f, 165.0f, 65.0f}, {82.0f, 165.0f, 225.0f}, {240.0f, 165.0f, 272.0f}, {290.0f, 165.0f, 114.0f}}}, White},
    {{{{290.0f, 0.0f, 114.0f}, {290.0f, 165.0f, 114.0f}, {240.0f, 165.0f, 272.0f}, {240.0f, 0.0f, 272.0f}}}, White},
    {{{{130.0f, 0.0f, 65.0f}, {130.0f, 165.0f, 65.0f}, {290.0f, 165.0f, 114.0f}, {290.0f, 0.0f, 114.0f}}}, White},
    {{{{82.0f, 0.0f, 225.0f}, {82.0f, 165.0f, 225.0f}, {130.0f, 165.0f, 65.0f}, {130.0f, 0.0f, 65.0f}}}, White},
    {{{{240.0f, 0.0f, 272.0f}, {240.0f, 165.0f, 272.0f}, {82.0f, 165.0f, 225.0f}, {82.0f, 0.0f, 225.0f}}}, White},
    // tall block: top, then four sides
    {{{{423.0f, 330.0f, 247.0f}, {265.0f, 330.0f, 296.0f}, {314.0f, 330.0f, 456.0f}, {472.0f, 330.0f, 406.0f}}}, White},
    {{{{423.0f, 0.0f, 247.0f}, {423.0f, 330.0f, 247.0f}, {472.0f, 330.0f, 406.0f}, {472.0f, 0.0f, 406.0f}}}, White},
    {{{{472.0f, 0.0f, 406.0f}, {472.0f, 330.0f, 406.0f}, {314.0f, 330.0f, 456.0f}, {314.0f, 0.0f, 456.0f}}}, White},
    {{{{314.0f, 0.0f, 456.0f}, {314.0f, 330.0f, 456.0f}, {265.0f, 330.0f, 296.0f}, {265.0f, 0.0f, 296.0f}}}, White},
    {{{{265.0f, 0.0f, 296.0f}, {265.0f, 330.0f, 296.0f}, {423.0f, 330.0f, 247.0f}, {423.0f, 0.0f, 247.0f}}}, White},
};

Material diffuse(const char* name, const Spectrum& kd) {
    Material m;
    m.name = name;
    m.kd = kd;
    return m;
}

// The published data gives the light a reflectance of about 0.78 (flat) beside its emission.
Material light() {
    Material m;
    m.name = "light";
    m.kd = Spectrum(0.78f);
    m.ke = Spectrum(17.0f, 12.0f, 4.0f);
    return m;
}

void build(Scene& scene) {
    scene.name = kName;
    // Added in CornellMaterial order, so an enumerator is its material id.
    scene.addMaterial(diffuse("white", Spectrum(0.73f)));
    scene.addMaterial(diffuse("red", Spectrum(0.65f, 0.05f, 0.05f)));
    scene.addMaterial(diffuse("green", Spectrum(0.12f, 0.45f, 0.15f)));
    scene.addMaterial(light());
    for (const Face& face : kFaces) addQuad(scene, face.corners, face.material);

    // Published camera: 35 mm lens, 25 mm x 25 mm film.
    Camera& cam = scene.camera;
    cam.eye = Vec3(278.0f, 273.0f, -800.0f);
    cam.forward = Vec3(0.0f, 0.0f, 1.0f);
    cam.up = Vec3(0.0f, 1.0f, 0.0f);
    cam.vfovDegrees = static_cast<float>(2.0 * std::atan(12.5 / 35.0) * 180.0 / 3.14159265358979323846);
    cam.width = 512;
    cam.height = 512;
    scene.cameraSet = true;
}

const std::vector<BuiltinSceneInfo>& scenes() {
    static const std::vector<BuiltinSceneInfo> list = {
        {kName,
         "classic Cornell box from the published Cornell Box Data (mm): white floor, ceiling and back "
         "wall, red left and green right wall, short and tall white blocks, all diffuse; ceiling "
         "area light of radiance (17, 12, 4) and reflectance 0.78; 35 mm pinhole camera, 512x512"},
    };
    return list;
}

bool make(const std::string& name, Scene& scene) {
    if (name != kName) return false;
    build(scene);
    return true;
}

}  // namespace

const Family kCornellFamily{&scenes, &make};

}  // namespace rt::builtin
