#include "accel/primitives.h"

#include <cmath>

namespace rt {

Aabb primitiveBounds(const Scene& scene, uint32_t id) {
    Aabb box;
    if (id < scene.triangles.size()) {
        const Triangle& tri = scene.triangles[id];
        for (const uint32_t v : tri.v) box.extend(scene.positions[v]);
        return box;
    }
    const Sphere& sphere = scene.spheres[id - scene.triangles.size()];
    // Centre +- radius in float may cut off the sphere's extremes.
    for (int axis = 0; axis < 3; ++axis) {
        box.lo[axis] = std::nextafter(sphere.center[axis] - sphere.radius, -kInfinity);
        box.hi[axis] = std::nextafter(sphere.center[axis] + sphere.radius, kInfinity);
    }
    return box;
}

std::vector<PrimRef> collectPrimitives(const Scene& scene) {
    std::vector<PrimRef> refs;
    // The most there can be: the pages of any left out are never touched.
    refs.reserve(scene.primitiveCount());
    const size_t triangleCount = scene.triangles.size();
    for (size_t i = 0; i < triangleCount; ++i) {
        const Triangle& tri = scene.triangles[i];
        const Vec3& p0 = scene.positions[tri.v[0]];
        const Vec3& p1 = scene.positions[tri.v[1]];
        const Vec3& p2 = scene.positions[tri.v[2]];
        if (!(glm::length(glm::cross(p1 - p0, p2 - p0)) > 0.0f)) continue;
        const Aabb box = primitiveBounds(scene, uint32_t(i));
        refs.push_back(PrimRef::of(box, box.center(), uint32_t(i)));
    }
    for (size_t i = 0; i < scene.spheres.size(); ++i) {
        if (!(scene.spheres[i].radius > 0.0f)) continue;
        const Aabb box = primitiveBounds(scene, uint32_t(triangleCount + i));
        refs.push_back(PrimRef::of(box, box.center(), uint32_t(triangleCount + i)));
    }
    return refs;
}

}  // namespace rt
