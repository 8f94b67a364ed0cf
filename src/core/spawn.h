// Robust ray origins: a point computed in floating point lies within an error box
// of the true surface point; offsetting the origin past that box along the normal,
// then one more ulp outward, keeps the new ray from hitting the surface it leaves.
// Scale-independent (Pharr, Jakob, Humphreys, PBR 3rd ed., sec. 3.9.5).
#pragma once
#include "core/math.h"

namespace rt {

// gamma(n) = n u / (1 - n u), u = 2^-24: the bound on n rounded float operations.
constexpr float errorGamma(int n) {
    return (n * 0x1p-24f) / (1.0f - n * 0x1p-24f);
}

// Origin for a ray leaving p (with absolute error pError per axis) into the
// hemisphere of w; n is the geometric normal (either orientation).
inline Vec3 offsetRayOrigin(const Vec3& p, const Vec3& pError, const Vec3& n, const Vec3& w) {
    const float d = glm::dot(glm::abs(n), pError);
    Vec3 offset = d * n;
    if (glm::dot(w, n) < 0.0f) offset = -offset;
    Vec3 po = p + offset;
    for (int i = 0; i < 3; ++i) {
        if (offset[i] > 0.0f) po[i] = nextFloatUp(po[i]);
        else if (offset[i] < 0.0f) po[i] = nextFloatDown(po[i]);
    }
    return po;
}

}  // namespace rt
