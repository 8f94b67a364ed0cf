// A ray and the closest-hit record the acceleration structure returns.
#pragma once
#include "core/math.h"

namespace rt {

// Points along the ray are org + t * dir for t in (0, tMax]. dir need not be unit
// length for the kernels, but the integrators always pass unit directions.
struct Ray {
    Vec3 org;
    Vec3 dir;
    float tMax = kInfinity;
};

constexpr uint32_t kNoPrimitive = 0xffffffffu;

// prim indexes the scene's primitive list: triangles first, then spheres.
// (u, v) are the barycentrics of v1 and v2 for a triangle; unused for spheres.
// On an instance (scene/instance.h), prim indexes its prototype's triangles and
// instance is 1 + the instance's index; 0 for the scene's own primitives, so zeroed
// hit records (packet kernels start from them) are the scene's own.
struct Hit {
    float t = kInfinity;
    uint32_t prim = kNoPrimitive;
    float u = 0.0f, v = 0.0f;
    uint32_t instance = 0;
    bool valid() const { return prim != kNoPrimitive; }
    bool onInstance() const { return instance != 0; }
    uint32_t instanceIndex() const { return instance - 1; }
};

}  // namespace rt
