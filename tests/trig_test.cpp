// The library-free trigonometry (core/trig.h) against double precision, over their
// whole domains: every float in [-pi/4, pi/4] near zero and a dense sweep elsewhere,
// and every 24-bit sample value u of a turn.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>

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

TEST_CASE("sinUpToPi is within 2 ulps of sin x on [0, pi]") {
    Worst worst;
    for (uint32_t k = 0; k <= (1u << 22); ++k) {
        const float x = float(k) * (kPi / float(1u << 22));
        if (x > kPi) break;
        const double exact = std::sin(double(x));
        worst.sin = std::fmax(worst.sin, ulpError(sinUpToPi(x), exact));
    }
    for (float x = 0x1p-30f; x < 1e-3f; x *= 1.01f) worst.sin = std::fmax(worst.sin, ulpError(sinUpToPi(x), std::sin(double(x))));
    MESSAGE("largest error: " << worst.sin << " ulp");
    CHECK(worst.sin <= 2.0);
}

TEST_CASE("atan2NonNegative is within 3 ulps of atan2 for y >= 0") {
    // The budget: the fold's difference and quotient (1 ulp), the series (1), and the
    // sum with pi/4 near 0.4, where the result has half the ulp of pi/4 (1).
    double worst = 0.0;
    // Directions all around the upper half plane, at several lengths, and the axes.
    for (uint32_t k = 0; k <= (1u << 20); ++k) {
        const double angle = 3.14159265358979323846 * double(k) / double(1u << 20);
        for (float length : {1e-20f, 1.0f, 3.7e15f}) {
            const float y = std::fmax(0.0f, float(length * std::sin(angle))), x = float(length * std::cos(angle));
            const double exact = std::atan2(double(y), double(x));
            if (exact == 0.0) CHECK(atan2NonNegative(y, x) == 0.0f);
            else worst = std::fmax(worst, ulpError(atan2NonNegative(y, x), exact));
        }
    }
    for (float t = 0x1p-30f; t < 1e-3f; t *= 1.01f) worst = std::fmax(worst, ulpError(atan2NonNegative(t, 1.0f), std::atan2(double(t), 1.0)));
    MESSAGE("largest error: " << worst << " ulp");
    CHECK(worst <= 3.0);
    CHECK(atan2NonNegative(0.0f, 0.0f) == 0.0f);
    CHECK(atan2NonNegative(0.0f, -1.0f) == kPi);
}

TEST_CASE("tanUpToHalfPi is correctly rounded on [0, pi/2]") {
    // Correctly rounded: within half an ulp of tan in double precision (whose own error,
    // about 1e-16 relative, is a billionth of a float ulp). Every float from 2^-12 up to
    // pi/2, 5 bit patterns at a time, the tiny ones where tan x = x, and the float just
    // below pi/2, where tan is near its pole.
    double worst = 0.0;
    const auto add = [&worst](float x) { worst = std::fmax(worst, ulpError(tanUpToHalfPi(x), std::tan(double(x)))); };
    uint32_t bits;
    const float start = 0x1p-12f, limit = std::nextafter(kPi / 2.0f, 0.0f);
    std::memcpy(&bits, &start, sizeof bits);
    for (;; bits += 5) {
        float x;
        std::memcpy(&x, &bits, sizeof x);
        if (x > limit) break;
        add(x);
    }
    for (float x = 0x1p-30f; x < start; x *= 1.001f) add(x);
    add(limit);
    MESSAGE("largest error: " << worst << " ulp");
    CHECK(worst <= 0.5 + 1e-6);
    CHECK(tanUpToHalfPi(0.0f) == 0.0f);
}

TEST_CASE("cosPi is within 5e-16 of cos(pi t) on [0, 1]") {
    // Against long double (1.7e-16 on x86-64); where long double is double (armhf) the
    // reference's own pi t rounds to 3.5e-16. The folds at 1/4 and 1/2 and the ends included.
    double worst = 0.0;
    for (uint32_t k = 0; k <= (1u << 20); ++k) {
        const double t = double(k) / double(1u << 20);
        const long double exact = std::cos(3.14159265358979323846264338327950288L * (long double)t);
        worst = std::fmax(worst, double(std::fabs((long double)cosPi(t) - exact)));
    }
    MESSAGE("largest error: " << worst);
    CHECK(worst <= 5e-16);
    CHECK(cosPi(0.0) == 1.0);
    CHECK(cosPi(1.0) == -1.0);
    CHECK(cosPi(0.5) == 0.0);
}
