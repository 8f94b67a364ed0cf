// The watertight test of triangle_test.h on kSimdWidth (triangle, ray) pairs at
// once: kSimdWidth triangles against one ray (single-ray leaves) or one triangle
// against kSimdWidth rays (packet leaves). The same operations in the same order,
// so every lane gives the scalar test's result bit for bit (tests check it); the
// scalar test stays separate as the reference.
#pragma once
#include "core/spawn.h"
#include "platform/simd.h"

// Forces the per-lane tests into the traversal loops: called out of line, their
// vector arguments and results go through memory on every leaf.
#if defined(__GNUC__)
#define RT_ACCEL_INLINE inline __attribute__((always_inline))
#else
#define RT_ACCEL_INLINE inline
#endif

namespace rt {

// The lanes of one test: t, the edge functions e1, e2 (barycentrics e / det) and det.
struct TriangleLanes {
    platform::vmask hit;  // t in (0, tMax]
    platform::vfloat t, e1, e2, det;

    // The barycentrics of p1 and p2 on `lane`, as intersectTriangle computes them.
    void barycentrics(int lane, float& u, float& v) const {
        alignas(64) float e1s[platform::kSimdWidth], e2s[platform::kSimdWidth], dets[platform::kSimdWidth];
        e1.store(e1s);
        e2.store(e2s);
        det.store(dets);
        const float invDet = 1.0f / dets[lane];
        u = e1s[lane] * invDet;
        v = e2s[lane] * invDet;
    }
};

namespace detail {

// Edge functions that rounded to 0 are recomputed in double (Woop et al. 2013,
// sec. 3), lane by lane: rare enough that a scalar loop costs nothing on average.
inline void recomputeEdgesInDouble(uint32_t lanes, const platform::vfloat shear[6], platform::vfloat& e0,
                                   platform::vfloat& e1, platform::vfloat& e2) {
    constexpr int W = platform::kSimdWidth;
    alignas(64) float s[6][W], e[3][W];
    for (int i = 0; i < 6; ++i) shear[i].store(s[i]);
    e0.store(e[0]);
    e1.store(e[1]);
    e2.store(e[2]);
    for (; lanes != 0; lanes &= lanes - 1) {
        const int i = platform::lowestBit(lanes);
        const double ax = s[0][i], ay = s[1][i], bx = s[2][i], by = s[3][i], cx = s[4][i], cy = s[5][i];
        e[0][i] = static_cast<float>(cx * by - cy * bx);
        e[1][i] = static_cast<float>(ax * cy - ay * cx);
        e[2][i] = static_cast<float>(bx * ay - by * ax);
    }
    e0 = platform::vfloat::load(e[0]);
    e1 = platform::vfloat::load(e[1]);
    e2 = platform::vfloat::load(e[2]);
}

inline platform::vfloat maxAbs(platform::vfloat x, platform::vfloat y, platform::vfloat z) {
    const platform::vfloat zero(0.0f);
    return platform::max(platform::max(platform::max(x, zero - x), platform::max(y, zero - y)),
                         platform::max(z, zero - z));
}

// triangle_test.h's tIsCertain on the lanes of `hit`, the same operations in the same
// order; the full bound only where some lane's triangle is not wholly in front.
inline platform::vmask tIsCertain(platform::vmask hit, platform::vfloat t, const platform::vfloat a[3],
                                  const platform::vfloat b[3], const platform::vfloat c[3], platform::vfloat sx,
                                  platform::vfloat sy, platform::vfloat sz, const platform::vfloat shear[6],
                                  platform::vfloat det) {
    using platform::vfloat;
    const vfloat zs[3] = {sz * a[2], sz * b[2], sz * c[2]};
    const vfloat maxZ = maxAbs(zs[0], zs[1], zs[2]);
    const platform::vmask front = platform::min(platform::min(zs[0], zs[1]), zs[2]) > vfloat(errorGamma(6)) * maxZ;
    if (platform::none(hit & !front)) return hit;
    const vfloat maxX = maxAbs(shear[0], shear[2], shear[4]), maxY = maxAbs(shear[1], shear[3], shear[5]);
    const vfloat maxU = maxAbs(a[0], b[0], c[0]), maxV = maxAbs(a[1], b[1], c[1]), maxW = maxAbs(a[2], b[2], c[2]);
    const vfloat deltaX = vfloat(errorGamma(3)) * (maxU + maxAbs(sx, sx, sx) * maxW) + vfloat(errorGamma(1)) * maxX;
    const vfloat deltaY = vfloat(errorGamma(3)) * (maxV + maxAbs(sy, sy, sy) * maxW) + vfloat(errorGamma(1)) * maxY;
    const vfloat deltaE = vfloat(2.0f) * (vfloat(errorGamma(2)) * maxX * maxY + deltaY * maxX + deltaX * maxY);
    const vfloat S = vfloat(3.0f) * deltaE / maxAbs(det, det, det);
    const vfloat spread = maxAbs(zs[0] - t, zs[1] - t, zs[2] - t);
    return hit & (front | ((S < vfloat(1.0f)) & (t > vfloat(1.0f + errorGamma(4)) * S / (vfloat(1.0f) - S) * spread +
                                                       vfloat(errorGamma(12)) * maxZ)));
}

}  // namespace detail

// a, b, c: the vertices minus the ray origin, in the ray's axis order (kx, ky, kz of
// WatertightRay); sx, sy, sz: the ray's shear.
RT_ACCEL_INLINE TriangleLanes intersectTriangleLanes(const platform::vfloat a[3], const platform::vfloat b[3],
                                            const platform::vfloat c[3], platform::vfloat sx, platform::vfloat sy,
                                            platform::vfloat sz, platform::vfloat tMax) {
    using platform::vfloat;
    using platform::vmask;
    const vfloat shear[6] = {a[0] - sx * a[2], a[1] - sy * a[2], b[0] - sx * b[2],
                             b[1] - sy * b[2], c[0] - sx * c[2], c[1] - sy * c[2]};
    const vfloat &ax = shear[0], &ay = shear[1], &bx = shear[2], &by = shear[3], &cx = shear[4], &cy = shear[5];
    vfloat e0 = cx * by - cy * bx;
    vfloat e1 = ax * cy - ay * cx;
    vfloat e2 = bx * ay - by * ax;
    const vfloat zero(0.0f);
    const vmask anyZero = (e0 == zero) | (e1 == zero) | (e2 == zero);
    if (platform::any(anyZero)) detail::recomputeEdgesInDouble(anyZero.bits(), shear, e0, e1, e2);
    const vmask negative = (e0 < zero) | (e1 < zero) | (e2 < zero);
    const vmask positive = (e0 > zero) | (e1 > zero) | (e2 > zero);
    const vfloat det = e0 + e1 + e2;
    const vfloat tScaled = e0 * (sz * a[2]) + e1 * (sz * b[2]) + e2 * (sz * c[2]);
    const vfloat t = tScaled / det;
    vmask hit = (!(negative & positive)) & (!(det == zero)) & (t > zero) & (t <= tMax);
    if (platform::any(hit)) hit = detail::tIsCertain(hit, t, a, b, c, sx, sy, sz, shear, det);
    return TriangleLanes{hit, t, e1, e2, det};
}

}  // namespace rt
