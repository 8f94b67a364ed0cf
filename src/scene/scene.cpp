#include "scene/scene.h"

namespace rt {

bool Scene::addTriangle(const Triangle& tri) {
    const Vec3& a = positions[tri.v[0]];
    const Vec3& b = positions[tri.v[1]];
    const Vec3& c = positions[tri.v[2]];
    const Vec3 cross = glm::cross(b - a, c - a);
    const float area2 = glm::length(cross);
    if (!(area2 > 0.0f) || !std::isfinite(area2)) {
        ++degenerateSkipped;
        return false;
    }
    triangles.push_back(tri);
    return true;
}

uint32_t Scene::addMaterial(const Material& m) {
    materials.push_back(m);
    return static_cast<uint32_t>(materials.size() - 1);
}

}  // namespace rt
