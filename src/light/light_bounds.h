// What a light tree knows of a set of emitters: their bounding box, their total power and
// an orientation cone holding every emitter's normal (Conty Estevez and Kulla 2018,
// "Importance sampling of many lights with adaptive tree splitting", sec. 4.1), and the
// union of two such sets. Every emitter of this renderer is Lambertian (a triangle's
// front, both sides if two-sided, or a sphere's outside), so the cone's emission angle
// theta_e (the paper's) is pi/2 for all of them and not stored.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/math.h"
#include "core/trig.h"

namespace rt {

// Normals within angle theta of axis; empty holds none, theta = pi holds all.
struct LightCone {
    Vec3 axis{0.0f, 0.0f, 1.0f};
    float theta = 0.0f;
    bool empty = true;

    static LightCone around(const Vec3& axis, float theta) { return {axis, theta, false}; }
};

// The smallest cone found by the paper's Algorithm 1 holding both.
inline LightCone unite(const LightCone& a, const LightCone& b) {
    if (a.empty) return b;
    if (b.empty) return a;
    const LightCone& wide = a.theta >= b.theta ? a : b;
    const LightCone& narrow = a.theta >= b.theta ? b : a;
    const float cosD = std::clamp(glm::dot(wide.axis, narrow.axis), -1.0f, 1.0f);
    const float thetaD = acosClamped(cosD);
    if (std::min(thetaD + narrow.theta, kPi) <= wide.theta) return wide;
    const float theta = 0.5f * (wide.theta + thetaD + narrow.theta);
    if (theta >= kPi) return LightCone::around(wide.axis, kPi);
    // Turn wide's axis toward narrow's by theta - wide.theta, in their common plane.
    const Vec3 ortho = narrow.axis - cosD * wide.axis;
    const float len = glm::length(ortho);
    if (!(len > 1e-7f)) return LightCone::around(wide.axis, kPi);  // opposite axes
    const float turn = theta - wide.theta;
    const SinCos t = sinCosAngle(turn);
    const Vec3 axis = glm::normalize(t.cos * wide.axis + t.sin * (ortho / len));
    // Rounding of the turned axis: widen by a little so both cones stay inside.
    return LightCone::around(axis, std::min(kPi, theta + 1e-5f));
}

struct LightBounds {
    Vec3 lo{kInfinity}, hi{-kInfinity};
    float power = 0.0f;
    LightCone cone;
    bool twoSided = false;  // some emitter emits to both sides of its normal
    float area = 0.0f;      // of the flat emitters (triangles): how much of the box they fill

    Vec3 centroid() const { return 0.5f * (lo + hi); }
};

inline LightBounds unite(const LightBounds& a, const LightBounds& b) {
    LightBounds u;
    u.lo = glm::min(a.lo, b.lo);
    u.hi = glm::max(a.hi, b.hi);
    u.power = a.power + b.power;
    u.cone = unite(a.cone, b.cone);
    u.twoSided = a.twoSided || b.twoSided;
    u.area = a.area + b.area;
    return u;
}

// The paper's orientation measure M_Omega (eq. 1) with theta_e = pi/2: the solid angle
// the cone's emission can reach, cosine weighted past theta_o. The build's cost.
inline float orientationMeasure(const LightCone& c) {
    const float thetaO = c.theta, thetaW = std::min(thetaO + 0.5f * kPi, kPi);
    const SinCos o = sinCosAngle(thetaO);
    return 2.0f * kPi * (1.0f - o.cos) +
           0.5f * kPi * (2.0f * thetaW * o.sin - sinCosAngle(thetaO - 2.0f * thetaW).cos - 2.0f * thetaO * o.sin + o.cos);
}

}  // namespace rt
