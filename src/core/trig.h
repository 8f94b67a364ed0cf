// Sine and cosine for the sampling warps from +, - and * alone, and atan2, acos, the
// camera's tangent and the environment map's cos(pi t) from those, / and sqrt (the last
// two in double): IEEE 754 rounds each exactly, so the bits of a
// sampled direction are the same with any C library (libm's sinf/cosf differ in their
// last bit between glibc, musl, macOS and MSVC) and the hot loop makes no library call.
// Accuracy: tests/trig_test.cpp measures the largest error against double precision over
// the whole domain.
#pragma once
#include "core/math.h"

namespace rt {

struct SinCos {
    float sin, cos;
};

// sin x and cos x for |x| <= pi/4: Taylor polynomials through x^9 and x^10, whose first
// omitted terms are below (pi/4)^11 / 11! = 1.8e-9 and (pi/4)^12 / 12! = 1.2e-10, far
// under an ulp of the result; Horner's rule in x^2.
inline SinCos sinCosQuarterPi(float x) {
    const float z = x * x;
    const float s = x + x * z * (-1.0f / 6.0f + z * (1.0f / 120.0f + z * (-1.0f / 5040.0f + z * (1.0f / 362880.0f))));
    const float c =
        1.0f + z * (-0.5f + z * (1.0f / 24.0f + z * (-1.0f / 720.0f + z * (1.0f / 40320.0f + z * (-1.0f / 3628800.0f)))));
    return {s, c};
}

// sin and cos of 2 pi u for u in [0, 1]: u is reduced to the nearest quarter turn q/4
// exactly (u - q/4 is exact by Sterbenz's lemma), the remainder's angle, in
// [-pi/4, pi/4], goes through the polynomials, and the quarter turns swap and negate.
inline SinCos sinCosTurns(float u) {
    const int q = int(4.0f * u + 0.5f);
    const SinCos r = sinCosQuarterPi((2.0f * kPi) * (u - 0.25f * float(q)));
    switch (q & 3) {
    case 1: return {r.cos, -r.sin};
    case 2: return {-r.sin, -r.cos};
    case 3: return {-r.cos, r.sin};
    default: return r;
    }
}

namespace detail {
// pi/4, pi/2 and pi in parts (Cody & Waite 1980): a high part with many low zero bits,
// so sums and differences with it round once, and the rest; pi in three parts, for
// sin x near pi, where the result is as small as pi - x.
constexpr float kQuarterPiHi = 0.78515625f, kQuarterPiLo = 2.4191339616663754e-4f;
constexpr float kHalfPiHi = 1.5703125f, kHalfPiLo = 4.8382679233327512e-4f;
constexpr float kPiHi = 3.140625f, kPiLo = 9.676535846665502e-4f, kPiLo2 = 5.126565838509123e-12f;
}  // namespace detail

// sin x for x in [0, pi]: onto [0, pi/4] by x itself, pi - x = (pi_hi - x) + pi_lo..., or
// x - pi/2 (whose cosine it is); pi_hi - x is exact near pi (Sterbenz), where the result
// is small and needs it.
inline float sinUpToPi(float x) {
    using namespace detail;
    if (x <= kPi / 4.0f) return sinCosQuarterPi(x).sin;
    if (x >= 3.0f * kPi / 4.0f) return sinCosQuarterPi(((kPiHi - x) + kPiLo) + kPiLo2).sin;
    return sinCosQuarterPi((x - kHalfPiHi) - kHalfPiLo).cos;
}

// atan2(y, x) for y >= 0 (the angle in [0, pi]): the ratio t of the smaller to the larger
// magnitude, in [0, 1], is folded onto [-tan(pi/8), tan(pi/8)] by atan t = pi/4 +
// atan((t - 1) / (t + 1)) above tan(pi/8), and the series t - t^3/3 + ... through t^19,
// whose first omitted term is below 0.4143^21 / 21 = 5e-10, takes it from there; the
// octant's reflections use the parts of pi/2 and pi.
inline float atan2NonNegative(float y, float x) {
    using namespace detail;
    const float ax = std::fabs(x);
    const bool steep = y > ax;
    const float big = steep ? y : ax, small = steep ? ax : y;
    if (!(big > 0.0f)) return x < 0.0f ? kPi : 0.0f;
    // The fold's (t - 1) / (t + 1) straight from the magnitudes: one rounding, not two.
    const bool folded = small > 0.41421356f * big;
    const float t = folded ? (small - big) / (small + big) : small / big;
    const float z = t * t;
    float series = -1.0f / 19.0f;  // (atan t - t) / t^3, by Horner's rule in z
    for (int k = 17; k >= 3; k -= 2) series = (k % 4 == 1 ? 1.0f : -1.0f) / float(k) + z * series;
    const float atanT = t + t * z * series;
    const float firstOctant = folded ? (atanT + kQuarterPiLo) + kQuarterPiHi : atanT;
    const float firstQuadrant = steep ? (kHalfPiHi - firstOctant) + kHalfPiLo : firstOctant;
    return x < 0.0f ? (kPiHi - firstQuadrant) + kPiLo : firstQuadrant;
}

// sin and cos of any angle x (radians) of moderate size, through sinCosTurns: x / (2 pi)
// reduced to its fraction of a turn, which rounds to about 1e-7 absolute: for the light
// tree's build, where the angles only shape the tree, and an environment map's rotation,
// not for the warps.
inline SinCos sinCosAngle(float x) {
    float turns = x * (0.5f / kPi);
    turns -= float(int(turns));
    if (turns < 0.0f) turns += 1.0f;
    return sinCosTurns(turns);
}

namespace detail {
// sin y / y and cos y for |y| <= pi/4 in double: series through y^17 and y^18, nested as
// 1 - z/(2 3) (1 - z/(4 5) (...)), whose first omitted terms are below 1e-19.
struct SinOverYCos {
    double sinOverY, cos;
};
inline SinOverYCos sinCosQuarterPiDouble(double y) {
    const double z = y * y;
    SinOverYCos r{1.0, 1.0};
    for (int k = 8; k >= 1; --k) r.sinOverY = 1.0 - z * r.sinOverY / double((2 * k) * (2 * k + 1));
    for (int k = 9; k >= 1; --k) r.cos = 1.0 - z * r.cos / double((2 * k - 1) * (2 * k));
    return r;
}
constexpr double kPiDouble = 3.14159265358979323846;
}  // namespace detail

// tan x for x in [0, pi/2], for the camera's field of view: sin y / cos y or its inverse
// for y = x or pi/2 - x in [0, pi/4] (pi/2 in two parts, so pi/2 - x is exact), all in
// double, rounded to float once: correctly rounded wherever tests/trig_test.cpp looks,
// where libm's tanf is not always (glibc 2.36 differs in 0.4% of the floats, 60 degrees
// among them); double's cost does not matter once a render.
inline float tanUpToHalfPi(float x) {
    constexpr double kHalfPiHi = 1.5707963267948966, kHalfPiLo = 6.123233995736766e-17;
    const bool nearHalfPi = x > kPi / 4.0f;
    const double y = nearHalfPi ? (kHalfPiHi - double(x)) + kHalfPiLo : double(x);
    const detail::SinOverYCos r = detail::sinCosQuarterPiDouble(y);
    const double sin = y * r.sinOverY;
    return float(nearHalfPi ? r.cos / sin : sin / r.cos);
}

// cos(pi t) for t in [0, 1] in double, for the environment map's row edges, whose solid
// angles are differences of nearby cosines: folded onto [0, 1/4] by cos(pi t) =
// -cos(pi (1 - t)) = -sin(pi (t - 1/2)), both differences exact (Sterbenz).
inline double cosPi(double t) {
    const bool flip = t > 0.5;
    if (flip) t = 1.0 - t;
    const bool viaSin = t > 0.25;
    const double y = detail::kPiDouble * (viaSin ? 0.5 - t : t);
    const detail::SinOverYCos r = detail::sinCosQuarterPiDouble(y);
    const double c = viaSin ? y * r.sinOverY : r.cos;
    return flip ? -c : c;
}

// acos x for x in [-1, 1] (clamped), as atan2(sqrt((1 - x)(1 + x)), x).
inline float acosClamped(float x) {
    const float c = x < -1.0f ? -1.0f : (x > 1.0f ? 1.0f : x);
    return atan2NonNegative(std::sqrt((1.0f - c) * (1.0f + c)), c);
}

}  // namespace rt
