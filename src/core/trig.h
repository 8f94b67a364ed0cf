// Sine and cosine for the sampling warps, from +, - and * alone: IEEE 754 rounds each
// exactly, so the bits of a sampled direction are the same with any C library
// (libm's sinf/cosf differ in their last bit between glibc, musl, macOS and MSVC) and
// the hot loop makes no library call. Accuracy: tests/trig_test.cpp measures the
// largest error against double precision over the whole domain.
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

}  // namespace rt
