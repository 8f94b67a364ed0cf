// The shadow ray from a surface point toward a light sample, shared by every method
// that tests a light's visibility.
#pragma once
#include "core/ray.h"
#include "core/spawn.h"
#include "light/light_set.h"
#include "scene/surface.h"

namespace rt {

// Shadow rays stop this fraction short of their target: both ends are already off
// their surfaces, the margin absorbs the rounding of the distance itself (pbrt's
// ShadowEpsilon; relative, so scale-free).
constexpr float kShadowEpsilon = 1e-4f;

// To ls.target when finite, else along ls.wi to infinity. finite is ls.finite, or a
// constant where the caller knows it (a kernel with area lights only).
inline Ray shadowRay(const SurfacePoint& sp, const LightSample& ls, bool finite) {
    Ray shadow;
    shadow.org = offsetRayOrigin(sp.p, sp.pError, sp.ng, ls.wi);
    if (finite) {
        const Vec3 d = ls.target - shadow.org;
        const float dist = glm::length(d);
        shadow.dir = d / dist;
        shadow.tMax = dist * (1.0f - kShadowEpsilon);
    } else {
        shadow.dir = ls.wi;
        shadow.tMax = kInfinity;
    }
    return shadow;
}

}  // namespace rt
