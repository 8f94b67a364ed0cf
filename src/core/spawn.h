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
//
// The offset along n is the error box's extent along n (pbrt), but never less than the
// box's largest side. The watertight triangle test (accel/triangle_test.h) has no
// conservative bound on t, and its t has an error relative to the triangle's own
// coordinates, not to p's error along n: on a plane whose coordinate along its normal is
// small next to its in-plane coordinates (a ground plane at z = 0: pError.z is exactly 0
// there, so is pbrt's offset), about a quarter of the rays spawned at grazing and middle
// angles found the plane again at a t of rounding size (bench/stability: the plane z = 0
// seen at grazing angles, 4% too dark). The largest side of the box is still the size of
// p's own float error (|offset| <= max(pError) or pbrt's value), so the offset stays
// tight; it costs nothing where pbrt's offset is already larger (any plane away from
// the origin, any sphere).
inline Vec3 offsetRayOrigin(const Vec3& p, const Vec3& pError, const Vec3& n, const Vec3& w) {
    const float d = std::fmax(glm::dot(glm::abs(n), pError), maxComponent(pError));
    Vec3 offset = d * n;
    if (glm::dot(w, n) < 0.0f) offset = -offset;
    Vec3 po = p + offset;
    for (int i = 0; i < 3; ++i) {
        if (offset[i] > 0.0f) po[i] = std::nextafter(po[i], kInfinity);
        else if (offset[i] < 0.0f) po[i] = std::nextafter(po[i], -kInfinity);
    }
    return po;
}

}  // namespace rt
