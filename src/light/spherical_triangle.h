// Sampling a triangle by the solid angle it subtends (Arvo 1995, "Stratified sampling
// of spherical triangles", SIGGRAPH): directions uniform over the spherical triangle
// that the corners project to on the unit sphere around the shading point, so the
// density is 1 / solid angle, constant over the light. Area sampling's density
// d^2 / (cos A) varies over a large or near light; this one does not.
//
// Float throughout, written against cancellation: great-circle normals and the solid
// angle from the exact edge vectors of the triangle (not from differences of the unit
// directions), angles from atan2 and chords (never acos of a dot product), 1 - cos
// from chords.
// Below kMinSphericalSolidAngle the corner angles lose their digits (the area is their
// sum minus pi) and above kMaxSphericalSolidAngle the point is nearly on the light:
// callers sample by area there. The choice depends only on the point and the triangle
// (useSphericalSampling), so a density evaluated later agrees with the sample's.
#pragma once
#include <cmath>

#include "core/math.h"
#include "core/trig.h"

namespace rt {

// Bounds of the solid angles sampled spherically (pbrt-v4 uses the same: below 3e-4 sr
// the triangle is far enough that area sampling is nearly uniform in solid angle anyway).
constexpr float kMinSphericalSolidAngle = 3e-4f;
constexpr float kMaxSphericalSolidAngle = 6.22f;

// Solid angle of triangle (p0, p1, p2) seen from p (Van Oosterom & Strackee 1983):
// tan(Omega / 2) = det[a b c] / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|), a = p0 - p, ...,
// here with unit vectors (the denominator divided by |a||b||c|) and the determinant
// as (p0 - p) . ((p1 - p0) x (p2 - p0)): the plane's distance times twice the area,
// without the cancellation of a triple product of nearly parallel vectors.
inline float triangleSolidAngle(const Vec3& p, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
    const Vec3 a = p0 - p, b = p1 - p, c = p2 - p;
    const float la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    if (!(la > 0.0f && lb > 0.0f && lc > 0.0f)) return 0.0f;
    const float ia = 1.0f / la, ib = 1.0f / lb, ic = 1.0f / lc;
    const Vec3 ua = a * ia, ub = b * ib, uc = c * ic;
    const float det = glm::dot(ua, glm::cross(p1 - p0, p2 - p0)) * (ib * ic);
    const float den = 1.0f + glm::dot(ua, ub) + glm::dot(ua, uc) + glm::dot(ub, uc);
    const float omega = 2.0f * atan2NonNegative(std::fabs(det), den);
    return std::isfinite(omega) ? omega : 0.0f;
}

// A cheap first test, without square roots or trigonometry: whether the solid angle of the
// triangle seen from p, estimated as |N . d| / (2 |d|^3) (N the triangle's normal of length
// twice its area, d from p to the centroid: area x cosine / distance^2), is at least
// minSolidAngle. Far triangles fail it before their solid angle is computed.
// Here with the triangle's centroid and N given (a light's, computed once).
inline bool nearEnoughForSphericalSampling(const Vec3& p, const Vec3& centroid, const Vec3& doubledAreaNormal,
                                           float minSolidAngle) {
    const Vec3 d = centroid - p;
    const float nd = glm::dot(doubledAreaNormal, d), dd = glm::dot(d, d);
    return nd * nd >= 4.0f * minSolidAngle * minSolidAngle * (dd * dd * dd);
}

// The centroid and N of triangle (p0, p1, p2), as the test above takes them.
inline Vec3 triangleCentroid(const Vec3& p0, const Vec3& p1, const Vec3& p2) { return (p0 + p1 + p2) * (1.0f / 3.0f); }
inline Vec3 doubledAreaNormal(const Vec3& p0, const Vec3& p1, const Vec3& p2) { return glm::cross(p1 - p0, p2 - p0); }

inline bool nearEnoughForSphericalSampling(const Vec3& p, const Vec3& p0, const Vec3& p1, const Vec3& p2,
                                           float minSolidAngle) {
    return nearEnoughForSphericalSampling(p, triangleCentroid(p0, p1, p2), doubledAreaNormal(p0, p1, p2),
                                          minSolidAngle);
}

// Whether a triangle of solid angle omega (triangleSolidAngle) is sampled spherically.
inline bool useSphericalSampling(float omega) {
    return omega >= kMinSphericalSolidAngle && omega <= kMaxSphericalSolidAngle;
}

// A direction uniform in the solid angle of triangle (p0, p1, p2) seen from p (Arvo 1995,
// sec. 2), returned as the barycentrics (b0, b1, b2) of the point of the triangle it
// meets; omega is triangleSolidAngle(p, p0, p1, p2). False where the triangle is
// degenerate as seen from p (a sample of probability zero: the density is still 1 / omega).
//
// Step 1 differs from Arvo's fig. 2 in how it finds C': his closed form for cos(AC')
// subtracts nearly equal cosines when the angle at A is small (a sliver: 5% off in float
// at 0.1 degree). Here arc AC' comes from the excess E of a triangle with sides b, c and
// the angle alpha between them, tan(E/2) = tan(b/2) tan(c/2) sin(alpha) / (1 + tan(b/2)
// tan(c/2) cos(alpha)), solved for b:  tan(b/2) = sin(E/2) / (tan(c/2) sin(alpha - E/2)),
// where alpha - E/2 > 0 in every spherical triangle. No differences of nearly equal terms,
// and four trigonometric functions in all (one atan2 here, two sines; the solid angle's
// atan2), core/trig.h's, so no library call.
inline bool sampleSphericalTriangle(const Vec3& p, const Vec3& p0, const Vec3& p1, const Vec3& p2, float omega,
                                    Vec2 u, Vec3& barycentric) {
    const Vec3 a = p0 - p, b = p1 - p, c = p2 - p;
    // Normals of the great circles through AB and AC, a x b = a x (p1 - p0) and
    // a x c = a x (p2 - p0), from the exact edge vectors; det[a b c] = a . (the
    // triangle's normal), without cancellation.
    const Vec3 nAB = glm::cross(a, p1 - p0), nAC = glm::cross(a, p2 - p0);
    const float det = glm::dot(a, glm::cross(p1 - p0, p2 - p0));
    const float la = glm::length(a), lb = glm::length(b), lAB = glm::length(nAB), lAC = glm::length(nAC);
    if (!(la > 0.0f && lb > 0.0f && lAB > 0.0f && lAC > 0.0f && omega > 0.0f)) return false;
    // The angle at A is the angle between the sides' normals (the tangents toward B and
    // C turned by 90 degrees about A): (a x b) x (a x c) = det a, so tan(alpha) =
    // |a| |det| / ((a x b) . (a x c)). Half of side c = arc AB: tan(c/2) = |a x b| /
    // (|a| |b| + a . b).
    const float alpha = atan2NonNegative(la * std::fabs(det), glm::dot(nAB, nAC));
    const float tanHalfCDen = la * lb + glm::dot(a, b);

    // Step 1 (Arvo eq. 3-5, solved as above): C' on arc AC such that triangle A B C' has
    // area u.x * omega, from tan(AC'/2) = y / x; cos and sin of AC' from the half-angle
    // tangent, without trigonometric calls.
    const float halfArea = 0.5f * u.x * omega;
    const float y = sinUpToPi(halfArea) * tanHalfCDen;
    const float x = lAB * sinUpToPi(alpha > halfArea ? alpha - halfArea : 0.0f);
    const float r = std::sqrt(x * x + y * y);
    if (!(r > 0.0f) || !std::isfinite(r)) return false;
    const float ir = 1.0f / r, cx = x * ir, sy = y * ir;
    const float cosArc = (cx - sy) * (cx + sy), sinArc = 2.0f * cx * sy;
    // A and the unit tangent at A toward C, (a x c) x a / (|a x c| |a|).
    const float ia = 1.0f / la;
    const Vec3 A = a * ia;
    const Vec3 towardC = glm::cross(nAC, a) * (ia / lAC);
    const Vec3 cPrime = cosArc * A + sinArc * towardC;
    const Vec3 B = b * (1.0f / lb);

    // Step 2 (Arvo eq. 6): a point on arc B C' with 1 - cos uniform in [0, 1 - C'.B].
    // 1 - C'.B from the chord; the tangent at B toward C' is (C' - B) + (1 - C'.B) B.
    const Vec3 chord = cPrime - B;
    const float oneMinusCos = 0.5f * glm::dot(chord, chord);
    Vec3 w = B;
    if (oneMinusCos > 0.0f) {
        const float h = u.y * oneMinusCos;
        const Vec3 towardCPrime = glm::normalize(chord + oneMinusCos * B);
        const float s2 = h * (2.0f - h);
        w = (1.0f - h) * B + std::sqrt(s2 > 0.0f ? s2 : 0.0f) * towardCPrime;
    }

    // Where w meets the triangle: barycentric i is proportional to the volume spanned by w
    // and the other two corners' vectors, b x c = b x (p2 - p1) and so on, all of the sign
    // of det[a b c]; clamped against rounding at the sides.
    const float sign = det < 0.0f ? -1.0f : 1.0f;
    const auto positive = [](float v) { return v > 0.0f ? v : 0.0f; };  // NaN -> 0; sum checked below
    const float w0 = positive(sign * glm::dot(w, glm::cross(b, p2 - p1)));
    const float w1 = positive(sign * glm::dot(w, glm::cross(c, p0 - p2)));
    const float w2 = positive(sign * glm::dot(w, nAB));
    const float sum = w0 + w1 + w2;
    if (!(sum > 0.0f) || !std::isfinite(sum) || !isFinite(w)) return false;
    barycentric = Vec3(w0, w1, w2) * (1.0f / sum);
    return true;
}

}  // namespace rt
