// The library-free sine and cosine (core/trig.h) against double precision, over their
// whole domains: every float in [-pi/4, pi/4] near zero and a dense sweep elsewhere,
// and every 24-bit sample value u of a turn.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/trig.h"

using namespace rt;

namespace {

// Error of `got` against the exact value in units of the float spacing at the exact
// value (one ulp of a result of that size), never below the spacing at 2^-24 so the
// zeros of sine and cosine do not ask for relative accuracy that no float angle has.
double ulpError(float got, double exact) {
    const double magnitude = std::fmax(std::fabs(exact), 0x1p-24);
    const double ulp = std::ldexp(1.0, std::ilogb(magnitude) - 23);
    return std::fabs(double(got) - exact) / ulp;
}

struct Worst {
    double sin = 0.0, cos = 0.0;
    void add(SinCos got, double angle) {
        sin = std::fmax(sin, ulpError(got.sin, std::sin(angle)));
        cos = std::fmax(cos, ulpError(got.cos, std::cos(angle)));
    }
};

}  // namespace

TEST_CASE("sinCosQuarterPi is within 2 ulps of double precision on [-pi/4, pi/4]") {
    Worst worst;
    const float limit = kPi / 4.0f;
    // Every float from 2^-12 up to pi/4 and its negative (about 2^23 values each side of
    // zero would be too many: step through the bit patterns 7 at a time) and all the
    // tiny ones where sin x = x.
    uint32_t bits;
    const float start = 0x1p-12f;
    std::memcpy(&bits, &start, sizeof bits);
    for (;; bits += 7) {
        float x;
        std::memcpy(&x, &bits, sizeof x);
        if (x > limit) break;
        worst.add(sinCosQuarterPi(x), double(x));
        worst.add(sinCosQuarterPi(-x), -double(x));
    }
    for (float x = 0x1p-30f; x < start; x *= 1.001f) worst.add(sinCosQuarterPi(x), double(x));
    worst.add(sinCosQuarterPi(0.0f), 0.0);
    worst.add(sinCosQuarterPi(limit), double(limit));
    MESSAGE("largest error: sin " << worst.sin << " ulp, cos " << worst.cos << " ulp");
    CHECK(worst.sin <= 2.0);
    CHECK(worst.cos <= 2.0);
}

TEST_CASE("sinCosTurns is within 2 ulps of sin and cos of 2 pi u for every 24-bit u") {
    // u = k 2^-24, what the samplers produce, and 1 itself; the angle of the float
    // 2 pi u is what the warps mean, so that is the reference.
    Worst worst;
    for (uint32_t k = 0; k <= (1u << 24); ++k) {
        const float u = float(k) * 0x1p-24f;
        worst.add(sinCosTurns(u), 2.0 * 3.14159265358979323846 * double(u));
    }
    MESSAGE("largest error: sin " << worst.sin << " ulp, cos " << worst.cos << " ulp");
    CHECK(worst.sin <= 2.0);
    CHECK(worst.cos <= 2.0);
}
