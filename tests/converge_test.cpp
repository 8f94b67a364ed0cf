// The convergence report's arithmetic (bench/converge_metrics.h, bench/converge_report.h):
// error metrics against hand-computed values on tiny images, the slope fit on synthetic
// 1/sqrt(n) data, time to a target, the bias flag.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "bench/converge_report.h"
#include "bench/converge_metrics.h"
#include "core/rng.h"

using namespace rt;
using namespace rt::bench;

TEST_CASE("convergence: error metrics of a tiny image by hand") {
    // Two values: the metrics compare value by value (pixels and channels alike).
    const std::vector<float> reference = {1.0f, 0.0f}, image = {1.5f, 0.1f};
    const ImageErrors e = imageErrors(image, reference, {});
    // Differences 0.5 and 0.1.
    CHECK(e.rmse == doctest::Approx(std::sqrt((0.25 + 0.01) / 2)));
    CHECK(e.relMse == doctest::Approx((0.25 / (1.0 + kRelMseEpsilon) + 0.01 / kRelMseEpsilon) / 2));
    CHECK(e.mae == doctest::Approx(0.3));
    CHECK(e.bias == doctest::Approx(0.3));
    const ImageErrors below = imageErrors({0.5f, -0.1f}, reference, {});
    CHECK(below.bias == doctest::Approx(-0.3));
    CHECK(below.mae == doctest::Approx(0.3));
    CHECK(imageErrors(reference, reference, {}).relMse == 0.0);

    // A noisy reference: halves 0.9 and 1.1 have mean 1 and variance of the mean 0.01,
    // which comes off the squared error.
    const std::vector<double> variance = referenceVariance({0.9f, 2.0f}, {1.1f, 2.0f});
    CHECK(variance[0] == doctest::Approx(0.01));
    CHECK(variance[1] == 0.0);
    const ImageErrors corrected = imageErrors({1.5f, 2.0f}, {1.0f, 2.0f}, variance);
    CHECK(corrected.rmse == doctest::Approx(std::sqrt((0.25 - 0.01) / 2)));
    CHECK(corrected.relMse == doctest::Approx((0.24 / (1.0 + kRelMseEpsilon)) / 2));
    CHECK(corrected.mae == doctest::Approx(0.25));
}

TEST_CASE("convergence: the log-log slope of synthetic 1/sqrt(n) errors") {
    std::vector<double> n, rmse, relMse, noisyRelMse, biasedRelMse;
    Rng rng(9, 9, 9);
    for (int k = 0; k < 12; ++k) {
        n.push_back(std::ldexp(1.0, k));
        rmse.push_back(3.0 / std::sqrt(n.back()));
        relMse.push_back(rmse.back() * rmse.back());
        noisyRelMse.push_back(relMse.back() * (0.8 + 0.4 * rng.next1D()));  // +-20% scatter
        biasedRelMse.push_back(0.5 + relMse.back());                        // a bias^2 of 0.5 under it
    }
    CHECK(logLogSlope(n, rmse) == doctest::Approx(-0.5));
    CHECK(logLogSlope(n, relMse) == doctest::Approx(-1.0));
    CHECK(std::fabs(logLogSlope(n, noisyRelMse) + 1.0) < 0.05);
    CHECK(logLogSlope(n, biasedRelMse) > kBiasedSlope);
    CHECK(std::isnan(logLogSlope({1.0}, {1.0})));
    CHECK(std::isnan(logLogSlope({2.0, 2.0}, {1.0, 3.0})));  // no spread in x

    // The same through a curve summary: the unbiased one is extrapolated, the biased flagged.
    Curve unbiased, biased;
    for (size_t k = 0; k < n.size(); ++k) {
        const int spp = int(n[k]);
        unbiased.points.push_back({spp, 0.01 * spp, {0, relMse[k], 0, 0}});
        biased.points.push_back({spp, 0.01 * spp, {0, biasedRelMse[k], 0, 0}});
    }
    const double lastSeconds = 0.01 * n.back(), lastRelMse = relMse.back();
    const CurveSummary u = summarize(unbiased, lastRelMse / 4);
    CHECK_FALSE(u.biased);
    CHECK(u.extrapolated);
    CHECK(u.timeToTarget == doctest::Approx(4 * lastSeconds));
    CHECK(u.efficiency == doctest::Approx(1.0 / (lastRelMse * lastSeconds)));
    const CurveSummary b = summarize(biased, 0.1);
    CHECK(b.biased);
    CHECK(std::isnan(b.timeToTarget));
}

TEST_CASE("convergence: time to reach a target, log-log between checkpoints") {
    const std::vector<double> seconds = {1.0, 2.0, 4.0}, error = {1.0, 0.5, 0.25};
    CHECK(timeToReach(seconds, error, 2.0) == 1.0);  // reached at once
    CHECK(timeToReach(seconds, error, 0.5) == doctest::Approx(2.0));
    CHECK(timeToReach(seconds, error, std::sqrt(0.5)) == doctest::Approx(std::sqrt(2.0)));
    CHECK(std::isnan(timeToReach(seconds, error, 0.1)));
    CHECK(efficiency(0.5, 4.0) == 0.5);
}

TEST_CASE("convergence: the automatic target is the 1-2-5 step at or above the median") {
    auto curve = [](double final) {
        Curve c;
        for (int spp = 1; spp <= 64; spp *= 2) c.points.push_back({spp, 0.01 * spp, {0, final * 64 / spp, 0, 0}});
        return c;
    };
    CHECK(automaticTarget({curve(0.03), curve(0.031), curve(0.02), curve(1.2)}) == doctest::Approx(0.05));
    CHECK(automaticTarget({curve(0.2)}) == doctest::Approx(0.2));  // exactly a step
    CHECK(automaticTarget({curve(0.21)}) == doctest::Approx(0.5));
}
