#include "scene/furnace.h"

namespace rt {

Scene furnaceSphere(Material inside, int size) {
    Scene s;
    s.name = "furnace";
    inside.twoSidedEmission = true;
    s.addMaterial(inside);
    s.spheres.push_back({Vec3(0.0f), 1.0f, 0});
    s.camera.eye = Vec3(0.0f);
    s.camera.forward = Vec3(0.0f, 0.0f, 1.0f);
    s.camera.vfovDegrees = 90.0f;
    s.camera.width = s.camera.height = size;
    s.cameraSet = true;
    return s;
}

}  // namespace rt
