// The convergence report's arithmetic (bench/converge_metrics.h, bench/converge_report.h):
// error metrics against hand-computed values on tiny images, the slope fit on synthetic
// 1/sqrt(n) data, time to a target, the bias flag.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bench/converge_peer.h"
#include "bench/converge_report.h"
#include "bench/converge_metrics.h"
#include "core/rng.h"
#include "platform/image.h"
#include "tests/scratch_dir.h"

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

TEST_CASE("convergence: the noise floor can take the error below zero, the RMSE stays at 0") {
    // Squared difference 0.01, the reference's variance 0.04: at the noise floor.
    const ImageErrors e = imageErrors({1.1f}, {1.0f}, {0.04});
    CHECK(e.rmse == 0.0);
    CHECK(e.relMse == doctest::Approx((0.01 - 0.04) / (1.0 + kRelMseEpsilon)));
    CHECK(e.mae == doctest::Approx(0.1));
}

namespace {
// relMSE = noise / n + floor at spp n = 1, 2, ..., 512, with seconds = setup + 0.01 n.
Curve syntheticCurve(const char* method, double noise, double floor, double setup) {
    Curve c;
    c.method = method;
    c.setupSeconds = setup;
    for (int spp = 1; spp <= 512; spp *= 2) c.points.push_back({spp, setup + 0.01 * spp, {0, noise / spp + floor, 0, 0}});
    return c;
}
}  // namespace

TEST_CASE("convergence: the slope is fitted on the tail, against rendering seconds") {
    // A setup of 10 s before 0.01 s per sample: against total seconds the curve would look
    // almost vertical; against rendering seconds it is the 1/n it is.
    const Curve slow = syntheticCurve("radiosity", 1.0, 0.0, 10.0);
    const CurveSummary s = summarize(slow, 1.0 / 2048);
    CHECK(s.slope == doctest::Approx(-1.0));
    CHECK_FALSE(s.biased);
    // The target is 4x below the last relMSE: 4x the rendering, the setup once.
    CHECK(s.extrapolated);
    CHECK(s.timeToTarget == doctest::Approx(10.0 + 4 * 5.12));
    CHECK(s.efficiency == doctest::Approx(512 / (10.0 + 5.12)));

    // Falling like 1/n at first, then level at a bias^2 of 0.003 (what radiosity does):
    // over all checkpoints from spp 4 the slope would be about -0.6 and pass as unbiased;
    // the last kFitPoints see the floor.
    const Curve floored = syntheticCurve("radiosity", 0.3, 0.003, 0.0);
    std::vector<double> seconds, relMse;
    for (const Checkpoint& p : floored.points)
        if (p.spp >= kFitFromSpp) {
            seconds.push_back(p.seconds);
            relMse.push_back(p.errors.relMse);
        }
    CHECK(logLogSlope(seconds, relMse) < kBiasedSlope);
    const CurveSummary f = summarize(floored, 0.001);
    CHECK(f.biased);
    CHECK(std::isnan(f.timeToTarget));  // below the floor: never, and no extrapolation
    CHECK(summarize(floored, 0.01).timeToTarget < 5.12);  // above it: reached within the budget
}

TEST_CASE("convergence: the table says in words which runs converge elsewhere") {
    SceneResult r;
    r.scene = "cornell";
    r.width = r.height = 8;
    r.reference = "test";
    r.referenceSpp = 1 << 16;
    r.curves = {syntheticCurve("pt-mis", 1.0, 0.0, 0.0), syntheticCurve("whitted", 0.1, 0.2, 0.0),
                syntheticCurve("radiosity", 0.1, 0.003, 0.25)};
    const std::string md = markdownSection(r, 0.01, "");
    CHECK(md.find("| pt-mis | independent | 512 | 5.12 | ") != std::string::npos);
    CHECK(md.find("| radiosity | independent | 512 | 5.37 (0.25) | ") != std::string::npos);  // setup shown
    CHECK(md.find("- pt-mis") == std::string::npos);
    CHECK(md.find("- whitted independent: relMSE 0.2") != std::string::npos);
    CHECK(md.find(findIntegrator("whitted")->description) != std::string::npos);
    CHECK(md.find("- radiosity independent: relMSE 0.0032") != std::string::npos);
    CHECK(md.find("Warning") == std::string::npos);  // 512 spp against 65536

    // The reference warning counts only the unbiased runs: they alone reach its noise.
    r.referenceSpp = 1024;
    CHECK(markdownSection(r, 0.01, "").find("Warning") != std::string::npos);  // pt-mis at 512
    r.curves.erase(r.curves.begin());
    CHECK(markdownSection(r, 0.01, "").find("Warning") == std::string::npos);
}

TEST_CASE("convergence: CSV rows and plot styles") {
    SceneResult r;
    r.scene = "s";
    Curve c;
    c.method = "pt-nee";
    c.sampler = SamplerKind::Sobol;
    c.points = {{4, 0.5, {0.25, 0.125, 0.2, -0.01}}};
    r.curves = {c, syntheticCurve("pt-mis", 1.0, 0.0, 0.0), c};
    r.curves[2].sampler = SamplerKind::Independent;
    const std::string csv = csvRows(r);
    CHECK(csv.substr(0, csv.find('\n') + 1) == "s,pt-nee,sobol,4,0.500000,0.25,0.125,0.2,-0.01,0\n");
    // One colour per method, whatever the sampler; sobol dashed.
    const std::string gp = gnuplotScript(r, "s.png");
    CHECK(gp.find("$curve0 using 1:2 with linespoints lc rgb '#1f77b4' pt 1 dt 2 title 'pt-nee sobol'") !=
          std::string::npos);
    CHECK(gp.find("$curve1 using 1:2 with linespoints lc rgb '#ff7f0e' pt 2 dt 1 title 'pt-mis independent'") !=
          std::string::npos);
    CHECK(gp.find("$curve2 using 1:2 with linespoints lc rgb '#1f77b4' pt 1 dt 1 title 'pt-nee independent'") !=
          std::string::npos);
}

TEST_CASE("convergence: a peer's PFM images become a curve against our reference") {
    test::ScratchDir dir;
    const std::vector<float> image = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};  // 2x2 pixels
    REQUIRE(platform::writePfm(dir.file("a.pfm"), 2, 2, image.data()).empty());

    std::vector<float> half = image;
    for (float& v : half) v *= 0.5f;
    REQUIRE(platform::writePfm(dir.file("b.pfm"), 2, 2, half.data()).empty());
    dir.write("peer.csv", "scene,method,threads,spp,seconds,image\n"
                          "box,cycles,1,1,0.5,b.pfm\nbox,cycles,1,2,1.0,a.pfm\nother,cycles,1,1,0.5,b.pfm\n"
                          "box,cycles,2,1,0.25,a.pfm\n");
    const Reference reference{image, {}, 0, "exact"};
    const std::vector<Curve> curves = peerCurves(dir.file("peer.csv"), "box", 2, 2, reference);
    REQUIRE(curves.size() == 2);  // one per thread count; the other scene's row skipped
    CHECK((curves[0].peer && curves[0].method == "cycles" && curves[0].threads == 1));
    REQUIRE(curves[0].points.size() == 2);
    CHECK(curves[0].points[0].errors.bias == doctest::Approx(-3.25));  // mean of half the values 1..12
    CHECK(curves[0].points[1].errors.rmse == 0.0);
    CHECK(curves[1].threads == 2);
    CHECK_THROWS_AS(peerCurves(dir.file("peer.csv"), "box", 4, 4, reference), InputError);  // other size
    dir.write("bad.csv", "header\nbox,cycles,1\n");
    CHECK_THROWS_AS(peerCurves(dir.file("bad.csv"), "box", 2, 2, reference), InputError);
    dir.write("short.pfm", "PF\n2 2\n-1.0\n1234");
    dir.write("short.csv", "scene,method,threads,spp,seconds,image\nbox,cycles,1,1,0.5,short.pfm\n");
    CHECK_THROWS_AS(peerCurves(dir.file("short.csv"), "box", 2, 2, reference), InputError);  // one line, no crash
}

TEST_CASE("convergence: time to a peer's RMSE, ours over theirs, thread counts in the labels") {
    // RMSE 1/sqrt(spp), one second per sample: an unbiased curve.
    auto curve = [](const char* method, double secondsPerSample, int threads, bool peer) {
        Curve c;
        c.method = method;
        c.threads = threads;
        c.peer = peer;
        for (int spp = 1; spp <= 64; spp *= 2)
            c.points.push_back({spp, spp * secondsPerSample, {1.0 / std::sqrt(spp), 1.0 / spp, 0.0, 0.001}});
        return c;
    };
    bool extrapolated = true;
    const Curve ours = curve("pt-mis", 0.5, 2, false);
    CHECK(timeToError(ours, &ImageErrors::rmse, 0.25, extrapolated) == doctest::Approx(8.0));  // spp 16
    CHECK_FALSE(extrapolated);
    // 256 spp, along the slope -1 of relMSE (and of MSE)
    CHECK(timeToError(ours, &ImageErrors::rmse, 1.0 / 16, extrapolated) == doctest::Approx(128.0).epsilon(0.01));
    CHECK(extrapolated);
    CHECK(timeToError(ours, &ImageErrors::relMse, 1.0 / 256, extrapolated) == doctest::Approx(128.0).epsilon(0.01));
    Curve flat = ours;  // an error that stops falling is never extrapolated
    for (Checkpoint& p : flat.points) p.errors.rmse = p.errors.relMse = 0.5;
    CHECK(std::isnan(timeToError(flat, &ImageErrors::rmse, 0.25, extrapolated)));

    SceneResult r;
    r.scene = "box";
    r.width = r.height = 4;
    r.referenceMean = 0.5;
    r.curves = {ours, curve("pt-mis", 1.0, 1, false), curve("cycles", 1.0, 2, true)};
    CHECK(curveLabel(r, r.curves[0]) == "pt-mis (2 threads)");
    const std::string md = peerSection(r);
    CHECK(md.find("### Ours against cycles, 2 threads") != std::string::npos);
    // Ours reaches cycles' 64-spp RMSE in 32 s, cycles in 64 s; the 1-thread curve is not compared.
    CHECK(md.find("| pt-mis | independent | 64 | 32.000 | 0.125 | 0.01562 | 0.501 | +0.001 (+0.1) | 32 s | 0.50x | "
                  "32 s | 0.50x |") != std::string::npos);
    CHECK(md.find("| cycles | its own | 64 | 64.000 | 0.125 | 0.01562 | 0.501 | +0.001 (+0.1) | 64 s | 1.00x | "
                  "64 s | 1.00x |") != std::string::npos);
    CHECK(md.find("| 32.000 |") == md.rfind("| 32.000 |"));
    r.curves.pop_back();
    CHECK(peerSection(r).empty());
}
