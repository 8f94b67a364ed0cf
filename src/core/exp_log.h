// exp, expm1, log and pow for the sampling warps, from +, -, *, / and bit operations
// alone, as core/trig.h does for sine and cosine: the same bits with any C library and
// no library call in the hot loop. tests/exp_log_test.cpp measures their largest error
// against double precision.
#pragma once
#include <cstdint>

#include "core/math.h"

namespace rt {
namespace detail {

// ln 2 in two parts (Cody & Waite 1980): the high part has 8 zero low bits, so k times it
// is exact for |k| < 2^8 and the reduction x - k ln 2 loses nothing to it.
constexpr float kLn2Hi = 0.693145751953125f;
constexpr float kLn2Lo = 1.428606765330187e-6f;

// e^r - 1 for |r| <= ln(2)/2: Taylor through r^8, whose first omitted term is below
// 0.347^9 / 9! = 2.0e-10 of a result of at least |r| / 2.
inline float expm1Reduced(float r) {
    return r + r * r *
                   (1.0f / 2.0f +
                    r * (1.0f / 6.0f +
                         r * (1.0f / 24.0f +
                              r * (1.0f / 120.0f + r * (1.0f / 720.0f + r * (1.0f / 5040.0f + r * (1.0f / 40320.0f)))))));
}

// x = k ln 2 + r with |r| <= ln(2)/2 (about; k rounded from x / ln 2).
struct ExpReduction {
    int k;
    float r;
};
inline ExpReduction reduceExp(float x) {
    const float kf = x * 1.44269504f;
    const int k = int(kf < 0.0f ? kf - 0.5f : kf + 0.5f);
    return {k, (x - float(k) * kLn2Hi) - float(k) * kLn2Lo};
}

// 2^k for -126 <= k <= 127, from the bits.
inline float powerOfTwo(int k) { return rt::bitsToFloat(uint32_t(127 + k) << 23); }

}  // namespace detail

// e^x. Below -87.3 the result would be subnormal: 0 (the warps never need one).
inline float fexp(float x) {
    if (!(x > -87.33654f)) return x != x ? x : 0.0f;
    if (x > 88.72283f) return kInfinity;
    // e^x = 2^k (1 + expm1(r)), the scaling in two steps so that k = 128 (where
    // 1 + expm1(r) < 1) and k = -126 stay in range.
    const detail::ExpReduction e = detail::reduceExp(x);
    const int k1 = e.k / 2;
    return (1.0f + detail::expm1Reduced(e.r)) * detail::powerOfTwo(k1) * detail::powerOfTwo(e.k - k1);
}

// e^x - 1, accurate relative to the result near 0 as well.
inline float fexpm1(float x) {
    if (std::fabs(x) <= 0.34657359f) return detail::expm1Reduced(x);
    if (!(x > -87.33654f && x < 88.0f)) return fexp(x) - 1.0f;
    // 2^k (1 + expm1(r)) - 1 = (2^k - 1) + 2^k expm1(r): 2^k - 1 is exact for
    // -24 <= k <= 24, and beyond that the 1 no longer shows.
    const detail::ExpReduction e = detail::reduceExp(x);
    const float scale = detail::powerOfTwo(e.k);
    return (scale - 1.0f) + scale * detail::expm1Reduced(e.r);
}

// ln x for finite x > 0 (0 gives -infinity, a negative x or NaN gives NaN).
inline float flog(float x) {
    if (!(x > 0.0f)) return x == 0.0f ? -kInfinity : (x - x) / 0.0f;
    if (x == kInfinity) return x;
    int e = 0;
    if (x < 0x1p-126f) {  // subnormal: scale into the normal range first
        x *= 0x1p23f;
        e = -23;
    }
    // x = 2^e m with m in [sqrt(1/2), sqrt(2)): exact, from the bits.
    const uint32_t bits = floatToBits(x);
    e += int(bits >> 23) - 127;
    float m = bitsToFloat((bits & 0x007fffffu) | 0x3f800000u);
    if (m > 1.41421356f) {
        m *= 0.5f;
        ++e;
    }
    // ln m = 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.172: the series through s^9,
    // whose first omitted term is below 2 s^11 / 11 = 7e-10 of the result. m - 1 is exact
    // (Sterbenz), so values near 1 keep their relative accuracy.
    const float s = (m - 1.0f) / (m + 1.0f);
    const float z = s * s;
    const float lnM = 2.0f * s + 2.0f * s * z * (1.0f / 3.0f + z * (1.0f / 5.0f + z * (1.0f / 7.0f + z * (1.0f / 9.0f))));
    const float ef = float(e);
    return ef * detail::kLn2Hi + (lnM + ef * detail::kLn2Lo);
}

// x^y for x >= 0 as e^(y ln x) (0^y = 0 for y > 0). The error grows with |y ln x|, the
// exponent whose rounding and ln's are magnified by it: 2 + 5 |y ln x| ulps at most
// (tests/exp_log_test.cpp), 6e-6 relative where a Phong lobe is above e^-20.
inline float fpow(float x, float y) {
    if (x == 0.0f) return y > 0.0f ? 0.0f : (y == 0.0f ? 1.0f : kInfinity);
    return fexp(y * flog(x));
}

}  // namespace rt
