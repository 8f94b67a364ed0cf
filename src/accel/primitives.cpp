#include "accel/primitives.h"

#include <cmath>

namespace rt {

AccelPrimitives collectPrimitives(const Scene& scene) {
    AccelPrimitives prims;
    prims.ids.reserve(scene.primitiveCount());
    prims.bounds.reserve(scene.primitiveCount());
    const size_t triangleCount = scene.triangles.size();
    for (size_t i = 0; i < triangleCount; ++i) {
        const Triangle& tri = scene.triangles[i];
        const Vec3& p0 = scene.positions[tri.v[0]];
        const Vec3& p1 = scene.positions[tri.v[1]];
        const Vec3& p2 = scene.positions[tri.v[2]];
        if (!(glm::length(glm::cross(p1 - p0, p2 - p0)) > 0.0f)) continue;
        Aabb box;
        box.extend(p0);
        box.extend(p1);
        box.extend(p2);
        prims.ids.push_back(static_cast<uint32_t>(i));
        prims.bounds.push_back(box);
    }
    for (size_t i = 0; i < scene.spheres.size(); ++i) {
        const Sphere& sphere = scene.spheres[i];
        if (!(sphere.radius > 0.0f)) continue;
        // Centre +- radius in float may cut off the sphere's extremes.
        Aabb box;
        for (int axis = 0; axis < 3; ++axis) {
            box.lo[axis] = std::nextafter(sphere.center[axis] - sphere.radius, -kInfinity);
            box.hi[axis] = std::nextafter(sphere.center[axis] + sphere.radius, kInfinity);
        }
        prims.ids.push_back(static_cast<uint32_t>(triangleCount + i));
        prims.bounds.push_back(box);
    }
    prims.centroids.reserve(prims.bounds.size());
    for (const Aabb& box : prims.bounds) prims.centroids.push_back(box.center());
    return prims;
}

}  // namespace rt
