// The scalar slab test (slab_test.h) of one ray against one box: the binary BVH's
// node test, and the instance accel's top level.
#pragma once
#include <array>
#include <cmath>

#include "accel/aabb.h"
#include "accel/slab_test.h"
#include "core/ray.h"

namespace rt {

// The per-ray part of the slab test (slab_test.h).
struct BoxRay {
    Vec3 org;
    Vec3 invDir;
    std::array<bool, 3> negative;

    explicit BoxRay(const Ray& ray) : org(ray.org), invDir(1.0f / ray.dir) {
        for (int axis = 0; axis < 3; ++axis) negative[axis] = std::signbit(invDir[axis]);
    }
};

// Whether the ray meets the box for some t in [0, tMax]; tEntry is where it enters.
inline bool hitBox(const Aabb& box, const BoxRay& ray, float tMax, float& tEntry) {
    float tNear = 0.0f;
    float tFar = tMax;
    for (int axis = 0; axis < 3; ++axis) {
        const float nearPlane = ray.negative[axis] ? box.hi[axis] : box.lo[axis];
        const float farPlane = ray.negative[axis] ? box.lo[axis] : box.hi[axis];
        const float tNearAxis = (nearPlane - ray.org[axis]) * ray.invDir[axis];
        const float tFarAxis = (farPlane - ray.org[axis]) * ray.invDir[axis] * kFarWidening;
        tNear = tNearAxis > tNear ? tNearAxis : tNear;
        tFar = tFarAxis < tFar ? tFarAxis : tFar;
    }
    tEntry = tNear;
    return tNear <= tFar;
}

}  // namespace rt
