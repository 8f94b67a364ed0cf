// Watertight ray/triangle intersection: Woop, Benthin & Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2(1), 2013. The triangle is moved into a space
// where the ray starts at the origin and runs along +z; there the hit test is the
// signs of three 2D edge functions. A vertex's transformed coordinates depend on
// the vertex and the ray only, and the edge function of a shared edge is the same
// expression with its products swapped, so its value is exactly negated in the
// neighbour: a ray through an edge or a vertex hits at least one of the triangles
// sharing it. Edge functions that round to exactly 0 are recomputed in double,
// where the products of floats are exact, as the paper does.
//
// No fixed epsilon anywhere, so the test is independent of the scene's scale. Requires
// IEEE float without contraction of a*b - c*d into a fused multiply-add (the
// Makefile builds with -ffp-contract=off): contraction would break the exact
// negation above.
#pragma once
#include <cmath>
#include <utility>

#include "core/math.h"
#include "core/spawn.h"

namespace rt {

// The per-ray part of the transformation: done once per ray.
struct WatertightRay {
    Vec3 org;
    int kx, ky, kz;  // kz: the dominant axis of the direction
    float sx, sy, sz;

    WatertightRay(const Vec3& origin, const Vec3& dir) : org(origin) {
        axisOrder(dir, kx, ky, kz);
        sx = dir[kx] / dir[kz];
        sy = dir[ky] / dir[kz];
        sz = 1.0f / dir[kz];
    }

    // The permutation alone (rays that share it can be tested together).
    static void axisOrder(const Vec3& dir, int& kx, int& ky, int& kz) {
        const Vec3 a = glm::abs(dir);
        kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
        kx = kz == 2 ? 0 : kz + 1;
        ky = kx == 2 ? 0 : kx + 1;
        // Swapping keeps the winding, so the edge functions keep their sign convention.
        if (dir[kz] < 0.0f) std::swap(kx, ky);
    }
};

// Whether a hit at t is certain: t exceeds a conservative bound on its rounding error.
// A ray within that bound may really be leaving the plane (its exact t negative), as
// every ray spawned from the triangle is; without the test, 8-20% of the rays spawned
// from slivers and long triangles found them again (tests/stability_test.cpp).
//
// The bound follows Pharr, Jakob & Humphreys (PBR 3rd ed., sec. 3.9.6) with two terms
// tightened. deltaX, deltaY bound the sheared coordinates' error (the translation
// p - org, the shear's product and difference, the shear factors taken as exact: they
// define the ray), deltaE each edge function's. Then t = sum e_i z_i / det errs by
// sum de_i (z_i - t_exact) / det plus the rounding of z and of the sum: with
// S = 3 deltaE / |det| < 1, by at most S / (1 - S) max|z_i - t| + gamma(12) max|z_i|.
// pbrt's has max|z_i| in the S term: the spread of z about t is the same where a ray
// leaves a triangle or skims a huge one, and tiny for a thin triangle seen head-on
// from afar (pbrt's bound rejected some of those). Where S >= 1 the edge functions'
// error rivals det (a sliver seen edge-on, a ray at grazing in its plane): t is
// unknown. Either way a hit on a triangle wholly in front of the origin (every z_i
// positive beyond its rounding) is certain: t, whatever the edge functions' errors,
// is a mean of the z_i with the weights e_i / det, of one sign where the test hits.
// (A ray leaving a triangle has a corner behind it: the origin is inside, up to the
// offset, which points along the ray.)
// The arguments are the test's own intermediates (a, b, c: the vertices minus the ray
// origin, in its axis order kx, ky, kz; sheared x, y; scaled z); max and products in
// one order, as triangle_test_simd.h repeats it lane by lane.
inline float maxAbs(float x, float y, float z) { return maxOf(maxOf(std::fabs(x), std::fabs(y)), std::fabs(z)); }

// The cheap sufficient case, tested first: the triangle is wholly in front.
inline bool whollyInFront(float az, float bz, float cz) {
    return minOf(minOf(az, bz), cz) > errorGamma(6) * maxAbs(az, bz, cz);
}

inline bool tIsCertain(float t, const Vec3& a, const Vec3& b, const Vec3& c, float sx, float sy, float ax,
                       float ay, float bx, float by, float cx, float cy, float az, float bz, float cz, float det) {
    if (whollyInFront(az, bz, cz)) return true;
    const float maxX = maxAbs(ax, bx, cx), maxY = maxAbs(ay, by, cy), maxZ = maxAbs(az, bz, cz);
    const float maxU = maxAbs(a.x, b.x, c.x), maxV = maxAbs(a.y, b.y, c.y), maxW = maxAbs(a.z, b.z, c.z);
    const float deltaX = errorGamma(3) * (maxU + std::fabs(sx) * maxW) + errorGamma(1) * maxX;
    const float deltaY = errorGamma(3) * (maxV + std::fabs(sy) * maxW) + errorGamma(1) * maxY;
    const float deltaE = 2.0f * (errorGamma(2) * maxX * maxY + deltaY * maxX + deltaX * maxY);
    const float S = 3.0f * deltaE / std::fabs(det);
    const float spread = maxAbs(az - t, bz - t, cz - t);
    return S < 1.0f && t > (1.0f + errorGamma(4)) * S / (1.0f - S) * spread + errorGamma(12) * maxZ;
}

struct TriangleHit {
    float t;
    float u, v;  // barycentrics of p1 and p2
};

// Hits from either side with t in (0, tMax], certain (tIsCertain). A ray in the triangle's plane
// never hits; a triangle of zero area may (rounding in the shear can leave its corners
// not quite collinear), so callers leave such triangles out. A ray whose origin is
// off the triangle's plane on the side it leaves (callers offset the origins of rays
// they spawn from surfaces past the point's error) never finds it again: its exact t
// is negative, so the computed one is at most the bound.
inline bool intersectTriangle(const WatertightRay& ray, const Vec3& p0, const Vec3& p1,
                              const Vec3& p2, float tMax, TriangleHit& hit) {
    const Vec3 a = p0 - ray.org;
    const Vec3 b = p1 - ray.org;
    const Vec3 c = p2 - ray.org;
    // Shear so the ray runs along z.
    const float ax = a[ray.kx] - ray.sx * a[ray.kz];
    const float ay = a[ray.ky] - ray.sy * a[ray.kz];
    const float bx = b[ray.kx] - ray.sx * b[ray.kz];
    const float by = b[ray.ky] - ray.sy * b[ray.kz];
    const float cx = c[ray.kx] - ray.sx * c[ray.kz];
    const float cy = c[ray.ky] - ray.sy * c[ray.kz];
    // Edge functions, each the weight of the vertex opposite its edge.
    float e0 = cx * by - cy * bx;  // edge p1 p2
    float e1 = ax * cy - ay * cx;  // edge p2 p0
    float e2 = bx * ay - by * ax;  // edge p0 p1
    if (e0 == 0.0f || e1 == 0.0f || e2 == 0.0f) {
        e0 = static_cast<float>(double(cx) * double(by) - double(cy) * double(bx));
        e1 = static_cast<float>(double(ax) * double(cy) - double(ay) * double(cx));
        e2 = static_cast<float>(double(bx) * double(ay) - double(by) * double(ax));
    }
    // Mixed signs: outside. Zeros count as inside, so both neighbours of an edge hit.
    if ((e0 < 0.0f || e1 < 0.0f || e2 < 0.0f) && (e0 > 0.0f || e1 > 0.0f || e2 > 0.0f)) return false;
    const float det = e0 + e1 + e2;
    if (det == 0.0f) return false;
    // Scale z and interpolate it.
    const float az = ray.sz * a[ray.kz];
    const float bz = ray.sz * b[ray.kz];
    const float cz = ray.sz * c[ray.kz];
    const float tScaled = e0 * az + e1 * bz + e2 * cz;
    // t by a division rather than the paper's reciprocal multiply: one rounding
    // less on the value callers use most.
    const float t = tScaled / det;
    if (!(t > 0.0f && t <= tMax)) return false;
    const Vec3 ak(a[ray.kx], a[ray.ky], a[ray.kz]), bk(b[ray.kx], b[ray.ky], b[ray.kz]), ck(c[ray.kx], c[ray.ky], c[ray.kz]);
    if (!tIsCertain(t, ak, bk, ck, ray.sx, ray.sy, ax, ay, bx, by, cx, cy, az, bz, cz, det)) return false;
    const float invDet = 1.0f / det;
    hit = TriangleHit{t, e1 * invDet, e2 * invDet};
    return true;
}

}  // namespace rt
