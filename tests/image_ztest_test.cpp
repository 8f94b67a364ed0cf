// The per-pixel image test (image_ztest.h): its distributions against known values,
// its false-alarm rate on synthetic data whose answer is known, and on renders: it
// accepts the same scene with other seeds and rejects images biased by a few percent.
#include <doctest/doctest.h>

#include "core/rng.h"
#include "image_ztest.h"

namespace rt {
namespace {

TEST_CASE("ztest: Student's t tail and the binomial limit against closed forms") {
    // nu = 1 is the Cauchy distribution: P(|T| >= t) = 1 - 2 atan(t) / pi.
    for (double t : {0.3, 1.0, 4.0, 100.0})
        CHECK(test::studentTwoSidedP(t, 1.0) == doctest::Approx(1.0 - 2.0 * std::atan(t) / M_PI).epsilon(1e-10));
    // nu = 2: P(|T| >= t) = 1 - t / sqrt(2 + t^2).
    for (double t : {0.5, 2.0, 30.0})
        CHECK(test::studentTwoSidedP(t, 2.0) == doctest::Approx(1.0 - t / std::sqrt(2.0 + t * t)).epsilon(1e-10));
    // Large nu tends to the normal distribution: P(|Z| >= 1.959964) = 0.05.
    CHECK(test::studentTwoSidedP(1.959964, 1e7) == doctest::Approx(0.05).epsilon(1e-5));
    // Tables: t_{0.975} for 15 degrees of freedom is 2.131, for 7.5 (non-integer) between 7 and 8's.
    CHECK(test::studentTwoSidedP(2.131450, 15.0) == doctest::Approx(0.05).epsilon(1e-5));
    const double p75 = test::studentTwoSidedP(2.35, 7.5);
    CHECK((p75 < test::studentTwoSidedP(2.35, 7.0) && p75 > test::studentTwoSidedP(2.35, 8.0)));
    CHECK(test::studentTwoSidedP(0.0, 5.0) == 1.0);

    // Binomial(10, 1/2): P(X >= 9) = 11/1024 = 0.0107, P(X >= 8) = 56/1024 = 0.0547.
    CHECK(test::binomialUpperLimit(10, 0.5, 0.05) == 8);
    CHECK(test::binomialUpperLimit(10, 0.5, 0.011) == 8);
    CHECK(test::binomialUpperLimit(10, 0.5, 0.0107) == 9);
    CHECK(test::binomialUpperLimit(10, 0.5, 0.0) == 10);
}

// K batches per pixel and channel drawn from N(mean, 1) (sum of 12 uniforms minus 6).
test::MeanImage gaussianBatches(int size, int batches, double shift, uint64_t seed) {
    test::MeanImage m;
    m.width = m.height = size;
    m.batches = batches;
    Rng rng(seed, 0, 0);
    for (int i = 0; i < size * size * 3; ++i) {
        double sum = 0.0, sum2 = 0.0;
        for (int k = 0; k < batches; ++k) {
            double g = -6.0;
            for (int u = 0; u < 12; ++u) g += rng.next1D();
            sum += 10.0 + shift + g;
            sum2 += (10.0 + shift + g) * (10.0 + shift + g);
        }
        m.mean.push_back(sum / batches);
        m.varianceOfMean.push_back((sum2 - sum * sum / batches) / (batches - 1) / batches);
    }
    return m;
}

TEST_CASE("ztest: false alarms at the stated rate with few batches, and power against a small shift") {
    // Rejections at the per-pixel level over 16 trials of 4096 pixels with 8 batches
    // each: 5% with exact p-values. Welch's test with estimated degrees of freedom is a
    // little conservative (about 4.5% here); a normal approximation of t would reject
    // 7% or more (P(|t_14| > 1.96) = 0.07, with at most 14 degrees of freedom).
    int rejected = 0, pixels = 0;
    for (uint64_t trial = 0; trial < 16; ++trial) {
        const test::ZTestResult r =
            test::zTest(gaussianBatches(64, 8, 0.0, 2 * trial), gaussianBatches(64, 8, 0.0, 2 * trial + 1));
        rejected += r.rejected;
        pixels += r.pixels;
        INFO("trial " << trial << ": " << r.describe());
        CHECK(r.pass());
    }
    const double rate = double(rejected) / pixels, sigma = std::sqrt(0.05 * 0.95 / pixels);
    INFO("rejected " << rate << " of the pixels");
    CHECK(rate < 0.05 + 5.0 * sigma);
    CHECK(rate > 0.04);

    // Against an exact reference the same holds (one term in Welch-Satterthwaite).
    CHECK(test::zTest(gaussianBatches(64, 8, 0.0, 99), test::exactImage(64, 64, Spectrum(10.0f))).pass());

    // A shift of half a standard error of the difference (0.5 sqrt(2/8)) in every pixel:
    // no single pixel stands out, but the count of rejections does (about 8% expected).
    const test::ZTestResult shifted =
        test::zTest(gaussianBatches(64, 8, 0.5 * std::sqrt(0.25), 7), gaussianBatches(64, 8, 0.0, 8));
    INFO(shifted.describe());
    CHECK_FALSE(shifted.pass());
    CHECK(shifted.outliers == 0);

    // One pixel 10 standard errors off is an outlier, though the count passes. With 16
    // batches: with 8, Student's tails need about 20 standard errors for that.
    test::MeanImage spot = gaussianBatches(64, 16, 0.0, 9);
    const test::MeanImage reference = gaussianBatches(64, 16, 0.0, 10);
    const test::ZTestOptions strict{1e-3, 0.05, 0.0};
    CHECK(test::zTest(spot, reference, strict).pass());
    spot.mean[3 * 2000 + 1] += 10.0 * std::sqrt(2.0 / 16.0);
    const test::ZTestResult spotted = test::zTest(spot, reference, strict);
    INFO(spotted.describe());
    CHECK_FALSE(spotted.pass());
    CHECK(spotted.outliers == 1);
    CHECK((spotted.worstX == 2000 % 64 && spotted.worstY == 2000 / 64 && spotted.worstChannel == 1));
}

// The scene's emission scaled by `factor` (every emitter): the image scales with it.
Scene withLightScaled(Scene scene, float factor) {
    for (Material& m : scene.materials) m.ke *= factor;
    for (PointLight& l : scene.pointLights) l.intensity *= factor;
    for (DirectionalLight& l : scene.directionalLights) l.irradiance *= factor;
    scene.background *= factor;
    return scene;
}

TEST_CASE("ztest on renders: other seeds accepted; depth 2 and a light 3% too bright rejected") {
    const Scene scene = test::builtinScene("cornell", 32);
    test::RenderJob job;
    job.threads = 2;
    job.spp = 32;
    job.seed = 1000;
    const test::MeanImage reference = test::meanOfBatches(test::renderBatches(scene, job, 16));
    job.spp = 16;
    job.seed = 2000;
    const test::ZTestResult accepted = test::zTest(test::meanOfBatches(test::renderBatches(scene, job, 16)), reference);
    INFO("same scene, other seeds: " << accepted.describe());
    CHECK(accepted.pass());

    // The same seeds as the accepted image: the bias is the only difference. A light
    // 3% too bright is found where the noise is far below 3%: the light's own pixels.
    const test::ZTestResult bright =
        test::zTest(test::meanOfBatches(test::renderBatches(withLightScaled(scene, 1.03f), job, 16)), reference);
    INFO("light x 1.03: " << bright.describe());
    CHECK(bright.outliers > bright.outlierLimit);

    job.integratorSettings.maxDepth = 2;  // direct light only: no indirect bounce
    const test::ZTestResult direct = test::zTest(test::meanOfBatches(test::renderBatches(scene, job, 16)), reference);
    INFO("max depth 2: " << direct.describe());
    CHECK(direct.rejected > direct.rejectedLimit);
    CHECK(direct.outliers > direct.outlierLimit);
}

TEST_CASE("ztest against an analytic image: the furnace, and its light 3% too bright") {
    // Le / (1 - rho) = 2 everywhere; per-pixel noise about 2% at 16 x 32 samples, so
    // a 3% bias moves every pixel's t by about 2 and the count of rejections shows it.
    test::RenderJob job;
    job.threads = 2;
    job.tile = 8;
    job.spp = 32;
    const test::MeanImage exact = test::exactImage(16, 16, Spectrum(2.0f));
    const test::ZTestResult accepted =
        test::zTest(test::meanOfBatches(test::renderBatches(test::furnaceSphere(0.5f, 1.0f), job, 16)), exact);
    INFO("furnace: " << accepted.describe());
    CHECK(accepted.pass());
    const test::ZTestResult bright =
        test::zTest(test::meanOfBatches(test::renderBatches(test::furnaceSphere(0.5f, 1.03f), job, 16)), exact);
    INFO("furnace, Le x 1.03: " << bright.describe());
    CHECK(bright.rejected > bright.rejectedLimit);
}

}  // namespace
}  // namespace rt
