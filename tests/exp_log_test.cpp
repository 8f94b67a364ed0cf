// The library-free exp, expm1, log and pow (core/exp_log.h) against double precision
// over their domains, stepping through the float bit patterns.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <functional>

#include "core/exp_log.h"

using namespace rt;

namespace {

// |got - exact| in ulps of a float of the exact value's size.
double ulpError(float got, double exact) {
    if (exact == 0.0) return got == 0.0f ? 0.0 : kInfinity;
    const double ulp = std::ldexp(1.0, std::ilogb(exact) - 23);
    return std::fabs(double(got) - exact) / ulp;
}

float fromBits(uint32_t b) { return bitsToFloat(b); }
uint32_t toBits(float f) { return floatToBits(f); }

// The largest error of f against exact over the floats of [lo, hi] of one sign, every
// step-th bit pattern and both ends.
double worstOver(float lo, float hi, uint32_t step, const std::function<float(float)>& f,
                 const std::function<double(double)>& exact) {
    double worst = 0.0;
    auto check = [&](float x) { worst = std::fmax(worst, ulpError(f(x), exact(double(x)))); };
    const bool negative = hi <= 0.0f;
    const uint32_t a = toBits(negative ? hi : lo), b = toBits(negative ? lo : hi);
    for (uint32_t bits = a; bits <= b && bits >= a; bits += step) check(fromBits(bits));
    check(lo);
    check(hi);
    return worst;
}

}  // namespace

TEST_CASE("fexp is within 2 ulps of e^x wherever the result is normal") {
    const double neg = worstOver(-87.33f, -0x1p-30f, 97, fexp, [](double x) { return std::exp(x); });
    const double pos = worstOver(0x1p-30f, 88.72f, 97, fexp, [](double x) { return std::exp(x); });
    MESSAGE("largest error: " << neg << " ulp (x < 0), " << pos << " ulp (x > 0)");
    CHECK(neg <= 2.0);
    CHECK(pos <= 2.0);
    CHECK(fexp(0.0f) == 1.0f);
    CHECK(fexp(-100.0f) == 0.0f);
    CHECK(fexp(100.0f) == kInfinity);
    CHECK(std::isnan(fexp(std::nanf(""))));
}

TEST_CASE("fexpm1 is within 2 ulps of e^x - 1, small arguments included") {
    auto exact = [](double x) { return std::expm1(x); };
    const double neg = worstOver(-20.0f, -0x1p-40f, 97, fexpm1, exact);
    const double pos = worstOver(0x1p-40f, 20.0f, 97, fexpm1, exact);
    MESSAGE("largest error: " << neg << " ulp (x < 0), " << pos << " ulp (x > 0)");
    CHECK(neg <= 2.0);
    CHECK(pos <= 2.0);
}

TEST_CASE("flog is within 2 ulps of ln x for every positive float, subnormals included") {
    auto exact = [](double x) { return std::log(x); };
    // Near 1 the result is small and needs the exact m - 1: every float there.
    const double nearOne = worstOver(0.5f, 2.0f, 1, flog, exact);
    const double all = worstOver(0x1p-149f, 0x1.fffffep127f, 61, flog, exact);
    MESSAGE("largest error: " << nearOne << " ulp on [1/2, 2], " << all << " ulp over all floats");
    CHECK(nearOne <= 2.0);
    CHECK(all <= 2.0);
    CHECK(flog(1.0f) == 0.0f);
    CHECK(flog(0.0f) == -kInfinity);
    CHECK(std::isnan(flog(-1.0f)));
}

TEST_CASE("fpow(c, n) for Phong lobes: error within 2 + 5 |n ln c| ulps") {
    // The bound: ln's 2 ulps and the product's half ulp are relative errors of the
    // exponent y ln x, which become |y ln x| times as large a relative error of the
    // result, up to 2 ulps of its binade each; plus e^x's own ulp and one to spare.
    // c in (0, 1], n from 0.5 to 1e5: the power-cosine pdf's arguments.
    double worstExcess = 0.0;
    for (float n : {0.5f, 1.0f, 2.0f, 10.0f, 100.0f, 1000.0f, 1e4f, 1e5f}) {
        for (uint32_t bits = toBits(1e-3f); bits <= toBits(1.0f); bits += 211) {
            const float c = fromBits(bits);
            const double exact = std::pow(double(c), double(n));
            if (exact < 0x1p-126) continue;  // fpow returns 0 where the result is subnormal
            const double allowed = 2.0 + 5.0 * std::fabs(double(n) * std::log(double(c)));
            worstExcess = std::fmax(worstExcess, ulpError(fpow(c, n), exact) / allowed);
        }
    }
    MESSAGE("largest error / (2 + 5 |n ln c|): " << worstExcess);
    CHECK(worstExcess <= 1.0);
    CHECK(fpow(0.0f, 3.0f) == 0.0f);
    CHECK(fpow(0.25f, 0.5f) == doctest::Approx(0.5f).epsilon(1e-7));
}
