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

struct TriangleHit {
    float t;
    float u, v;  // barycentrics of p1 and p2
};

// Hits from either side with t in (0, tMax]. A ray in the triangle's plane never
// hits; a triangle of zero area may (rounding in the shear can leave its corners
// not quite collinear), so callers leave such triangles out. A ray starting on
// the triangle may find it again at a t of rounding size (unless the origin lies
// exactly in the plane and the plane is normal to the dominant axis, or the origin
// is a vertex): callers offset the origins of rays they spawn from surfaces.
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
    const float invDet = 1.0f / det;
    hit = TriangleHit{t, e1 * invDet, e2 * invDet};
    return true;
}

}  // namespace rt
