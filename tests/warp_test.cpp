// Warping functions against their densities (chi-square, normalisation, domain), and the
// chi-square helper itself.
#include <doctest/doctest.h>

#include <functional>
#include <iterator>

#include "core/rng.h"
#include "core/warp.h"
#include "tests/chi_square.h"

using namespace rt;
using rt::test::chiSquare;
using rt::test::regularizedGammaQ;
using rt::test::sidakAlpha;
using rt::test::SphericalHistogram;

namespace {

constexpr int kSamples = 200000;
constexpr double kAlpha = 0.01;  // chance that a correct warp fails any chi-square test here
constexpr float kLargestBelowOne = 0x1.fffffep-1f;  // what Rng::next1D can return at most

struct SphericalWarp {
    const char* name;
    std::function<Vec3(Vec2)> sample;
    std::function<float(const Vec3&)> pdfW;
    double cap;  // 1 - cos theta of the histogram's cap (2: whole sphere)
    bool hemisphere;
    double exponent;  // of a power-cosine lobe, else 0
};

SphericalWarp powerCosineWarp(const char* name, float n) {
    // A cap with (1 - cap)^(n+1) ~ e^-16 of the lobe outside resolves the sharp lobes.
    return {name, [n](Vec2 u) { return samplePowerCosine(u, n); },
            [n](const Vec3& w) { return powerCosinePdfW(w.z, n); }, std::fmin(2.0, 16.0 / (n + 1.0)), true, n};
}

const SphericalWarp kSphericalWarps[] = {
    {"cosine hemisphere", sampleCosineHemisphere, [](const Vec3& w) { return cosineHemispherePdfW(w.z); },
     2.0, true, 0.0},
    {"uniform hemisphere", sampleUniformHemisphere,
     [](const Vec3& w) { return w.z >= 0.0f ? uniformHemispherePdfW() : 0.0f; }, 2.0, true, 0.0},
    {"uniform sphere", sampleUniformSphere, [](const Vec3&) { return uniformSpherePdfW(); }, 2.0, false, 0.0},
    powerCosineWarp("power cosine n=1", 1.0f),
    powerCosineWarp("power cosine n=10", 10.0f),
    powerCosineWarp("power cosine n=90", 90.0f),
    powerCosineWarp("power cosine n=1000", 1000.0f),
    powerCosineWarp("power cosine n=1e5", 1e5f),
};

// Spherical warps plus the disk and the triangle.
constexpr int kChiSquareTests = int(std::size(kSphericalWarps)) + 2;

Vec2 next2D(Rng& rng) {
    const float x = rng.next1D();
    return Vec2(x, rng.next1D());
}

const float kEdgeU[] = {0.0f, 0.5f, kLargestBelowOne};

}  // namespace

TEST_CASE("chi-square helper: incomplete gamma matches closed forms") {
    // Q(1, x) = e^-x; Q(1/2, x) = erfc(sqrt x); for integer k, Q(k, x) is the Poisson
    // probability of fewer than k events with mean x. Both branches (x < a+1 and x > a+1).
    for (double x : {0.1, 1.0, 2.5, 10.0, 40.0}) {
        CHECK(regularizedGammaQ(1.0, x) == doctest::Approx(std::exp(-x)).epsilon(1e-12));
        CHECK(regularizedGammaQ(0.5, x) == doctest::Approx(std::erfc(std::sqrt(x))).epsilon(1e-10));
    }
    for (const std::pair<int, double>& poisson : {std::pair{5, 3.2}, {50, 40.0}, {50, 60.0}, {300, 330.0}}) {
        const int k = poisson.first;
        const double x = poisson.second;
        double term = std::exp(-x), sum = 0.0;
        for (int i = 0; i < k; ++i) {
            sum += term;
            term *= x / (i + 1);
        }
        CAPTURE(k);
        CAPTURE(x);
        CHECK(regularizedGammaQ(k, x) == doctest::Approx(sum).epsilon(1e-10));
    }
    CHECK(regularizedGammaQ(3.0, 0.0) == 1.0);
}

TEST_CASE("chi-square helper: rejects a density that does not match the samples") {
    // Power of the test itself: a check that cannot fail is not a check.
    Rng rng(7, 0, 0);
    SphericalHistogram cosineVsUniform(Frame(), 16, 32);
    SphericalHistogram sharpVsWider(Frame(), 16, 32, 16.0 / 1001.0);
    for (int i = 0; i < kSamples; ++i) {
        cosineVsUniform.add(sampleCosineHemisphere(next2D(rng)));
        sharpVsWider.add(samplePowerCosine(next2D(rng), 1000.0f));
    }
    const auto uniform = cosineVsUniform.test([](const Vec3& w) { return w.z >= 0.0f ? uniformHemispherePdfW() : 0.0f; });
    const auto wider = sharpVsWider.test([](const Vec3& w) { return powerCosinePdfW(w.z, 1100.0f); });
    CHECK_MESSAGE(uniform.pValue < 1e-10, uniform.describe());
    CHECK_MESSAGE(wider.pValue < 1e-10, wider.describe());

    SphericalHistogram outside(Frame(), 4, 8);
    outside.add(Vec3(0.0f, 0.0f, -1.0f));
    const auto zero = outside.test([](const Vec3& w) { return cosineHemispherePdfW(w.z); });
    CHECK_MESSAGE(!zero.failure.empty(), "a sample where the pdf is zero must fail outright");
}

TEST_CASE("warps: spherical warps match their pdf, which integrates to one") {
    const double alpha = sidakAlpha(kAlpha, kChiSquareTests);
    uint64_t stream = 0;
    for (const SphericalWarp& warp : kSphericalWarps) {
        INFO(std::string(warp.name));
        Rng rng(11, ++stream, 0);
        SphericalHistogram histogram(Frame(), 16, 32, warp.cap);
        int outsideDomain = 0;
        for (int i = 0; i < kSamples; ++i) {
            const Vec3 w = warp.sample(next2D(rng));
            histogram.add(w);
            const bool unit = std::fabs(glm::length(w) - 1.0f) < 1e-6f;
            if (!unit || (warp.hemisphere && w.z < 0.0f)) ++outsideDomain;
        }
        CHECK(outsideDomain == 0);
        double integral;
        const auto result = histogram.test(warp.pdfW, &integral);
        CHECK_MESSAGE(result.passes(alpha), result.describe());
        // The cubature keeps each cell within 2e-3 of its integral, and its errors are not
        // all of one sign: over the sphere it lands far closer. But pdf(float cos) is a
        // staircase with steps of n 2^-24 relative near cos = 1, and a ring of cells shares
        // its nodes in theta, so sharp lobes are only good to about that.
        CHECK(integral == doctest::Approx(1.0).epsilon(1e-4 + warp.exponent * 0x1p-24));

        for (float ux : kEdgeU) {
            for (float uy : kEdgeU) {
                const Vec3 w = warp.sample(Vec2(ux, uy));
                CAPTURE(ux);
                CAPTURE(uy);
                CHECK(isFinite(w));
                CHECK(std::fabs(glm::length(w) - 1.0f) < 1e-6f);
                CHECK(std::isfinite(warp.pdfW(w)));
                if (warp.hemisphere) CHECK(w.z >= 0.0f);
            }
        }
    }
}

TEST_CASE("warps: power cosine stays strictly inside its hemisphere, also at u = 1 - 2^-24") {
    // cos = (1 - u)^(1/(n+1)) > 0 for every u Rng can produce, so the pdf never sees 0.
    for (float n : {0.0f, 1.0f, 90.0f, 1e5f}) {
        const Vec3 w = samplePowerCosine(Vec2(kLargestBelowOne, 0.25f), n);
        CAPTURE(n);
        CHECK(w.z > 0.0f);
        CHECK(powerCosinePdfW(w.z, n) > 0.0f);
        CHECK(samplePowerCosine(Vec2(0.0f, 0.0f), n).z == 1.0f);
    }
}

TEST_CASE("warps: concentric disk is uniform on the unit disk") {
    // Cells of equal area in (r^2, phi): each expects exactly N / cells, no cubature needed.
    constexpr int kRadial = 16, kAngular = 32;
    std::vector<double> observed(kRadial * kAngular, 0.0);
    Rng rng(12, 0, 0);
    int outsideDomain = 0;
    for (int i = 0; i < kSamples; ++i) {
        const Vec2 p = sampleConcentricDisk(next2D(rng));
        const float r2 = glm::dot(p, p);
        if (r2 > 1.0f + 1e-6f) ++outsideDomain;
        double phi = std::atan2(double(p.y), double(p.x));
        if (phi < 0.0) phi += 2.0 * kPi;
        const int a = std::min(int(r2 * kRadial), kRadial - 1);
        const int b = std::min(int(phi / (2.0 * kPi) * kAngular), kAngular - 1);
        observed[size_t(a * kAngular + b)] += 1.0;
    }
    CHECK(outsideDomain == 0);
    const std::vector<double> expected(observed.size(), double(kSamples) / observed.size());
    const auto result = chiSquare(observed, expected);
    CHECK_MESSAGE(result.passes(sidakAlpha(kAlpha, kChiSquareTests)), result.describe());
    for (float ux : kEdgeU)
        for (float uy : kEdgeU) CHECK(glm::length(sampleConcentricDisk(Vec2(ux, uy))) <= 1.0f + 1e-6f);
}

TEST_CASE("warps: triangle barycentrics are uniform on the triangle") {
    // A k x k grid over (b1, b2): cells below the diagonal hold twice their area in
    // probability (density 2), cells the diagonal halves hold exactly half of that.
    constexpr int kGrid = 24;
    std::vector<double> observed(kGrid * kGrid, 0.0), expected(kGrid * kGrid, 0.0);
    const double cellProbability = 2.0 / (kGrid * kGrid);
    for (int i = 0; i < kGrid; ++i)
        for (int j = 0; j < kGrid; ++j)
            expected[size_t(i * kGrid + j)] =
                kSamples * (i + j + 1 < kGrid ? cellProbability : i + j + 1 == kGrid ? 0.5 * cellProbability : 0.0);
    Rng rng(13, 0, 0);
    int outsideDomain = 0;
    for (int k = 0; k < kSamples; ++k) {
        const Vec2 b = sampleUniformTriangle(next2D(rng));
        if (b.x < 0.0f || b.y < 0.0f || b.x + b.y > 1.0f + 1e-6f) ++outsideDomain;
        const int i = std::min(int(b.x * kGrid), kGrid - 1);
        const int j = std::min(int(b.y * kGrid), kGrid - 1);
        observed[size_t(i * kGrid + j)] += 1.0;
    }
    CHECK(outsideDomain == 0);
    const auto result = chiSquare(observed, expected);
    CHECK_MESSAGE(result.passes(sidakAlpha(kAlpha, kChiSquareTests)), result.describe());
    for (float ux : kEdgeU) {
        for (float uy : kEdgeU) {
            const Vec2 b = sampleUniformTriangle(Vec2(ux, uy));
            CHECK((b.x >= 0.0f && b.y >= 0.0f && b.x + b.y <= 1.0f));
        }
    }
}
