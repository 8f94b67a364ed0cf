// Ray/sphere intersection in double, after Haines, Günther & Akenine-Möller,
// "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems, ch. 7,
// 2019: the discriminant from the ray's perpendicular offset from the centre
// (no cancellation in b^2 - ac), and the root pair that avoids cancellation in
// -b +- sqrt(disc) (Press et al., Numerical Recipes, the quadratic formula).
#pragma once
#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/math.h"

namespace rt {

// An origin closer to the surface than this, relative to the sphere's scale
// (largest |centre coordinate| + radius), counts as on the surface. About 32 float
// ulps: a hit point rounded to float, or projected back onto the sphere, lies
// within it, so a ray leaving such a point does not find the sphere again at t ~ 0.
constexpr double kSphereSurfaceTolerance = 0x1p-19;

// The nearest hit with t in (0, tMax]. From inside the sphere (or on its
// surface, heading in) that is the far side; from the surface heading out, none.
inline bool intersectSphere(const Vec3& org, const Vec3& dir, const Vec3& center, float radius,
                            float tMax, float& tHit) {
    assert(radius > 0.0f);
    const DVec3 f = DVec3(org) - DVec3(center);
    const DVec3 d(dir);
    const double r = radius;
    const double a = glm::dot(d, d);
    const double b = glm::dot(f, d);  // half the linear coefficient
    const DVec3 perpendicular = f - (b / a) * d;
    const double disc = a * (r * r - glm::dot(perpendicular, perpendicular));  // b^2 - a c
    if (disc < 0.0) return false;

    const double c = glm::dot(f, f) - r * r;
    const double signedDistance = c / (std::sqrt(glm::dot(f, f)) + r);  // |f| - r, stably
    const double tolerance = kSphereSurfaceTolerance * (maxComponent(glm::abs(center)) + r);
    double t;
    if (std::fabs(signedDistance) <= tolerance) {
        // Roots 0 (the origin itself) and -2b/a (the far side); a far side within
        // the tolerance is the origin again.
        t = -2.0 * b / a;
        if (t * std::sqrt(a) <= tolerance) return false;
    } else {
        const double q = -(b + std::copysign(std::sqrt(disc), b));
        const double t0 = c / q;
        const double t1 = q / a;
        // Outside both roots have one sign; inside the near one is negative.
        t = signedDistance > 0.0 ? std::min(t0, t1) : std::max(t0, t1);
    }
    // Check after rounding: a tiny positive double may round to 0.
    const float tFloat = static_cast<float>(t);
    if (!(tFloat > 0.0f && tFloat <= tMax)) return false;
    tHit = tFloat;
    return true;
}

}  // namespace rt
