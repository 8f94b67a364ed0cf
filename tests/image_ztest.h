// A per-pixel statistical test of a render against a reference: "this image converges
// to that one", asserted pixel by pixel rather than by region means or by eye.
//
// Each image is the mean of K independent batch renders (different seeds), which gives
// every pixel and channel a mean and the variance of that mean. Per channel, Welch's
// t-test of the difference (t = d / sqrt(vA + vB), Welch-Satterthwaite degrees of
// freedom, so few batches do not make the tails too thin); per pixel, the smallest of
// the three channels' p-values, Sidak-corrected for the three (p = 1 - (1 - p_min)^3;
// exact for independent channels, conservative for correlated ones). Two checks:
//   outliers  pixels with p below the Sidak level of the whole image,
//             1 - (1 - alpha)^(1/N): a pixel (or a small region) far off. A few are
//             allowed (outlierFraction): where a rare path (a caustic) was missed by
//             every batch, a pixel's variance is underestimated and its t-statistic large.
//   rejected  pixels with p < pixelAlpha: under the null hypothesis their count is
//             Binomial(N, pixelAlpha), and it may not exceed that distribution's
//             1 - alpha quantile. A small bias spread over the image (a light 3% too
//             bright) moves every pixel's t a little and shows up here, long before any
//             single pixel stands out.
// The count has power only against a bias comparable to the pixels' standard errors:
// a bias of 1% under 5% noise per pixel needs a region mean (checkRegionsAgree in
// render_harness.h), which pools the pixels. The two complement each other.
// Use 16 batches or more per image: with fewer, Student's heavy tails let only pixels
// some 20 standard errors off count as outliers. An analytic reference has variance 0
// (exactImage). Welch's test is slightly conservative: about 4.5% of pixels fall below
// pixelAlpha = 5% when the images agree (tests/image_ztest_test.cpp).
#pragma once
#include <doctest/doctest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "render_harness.h"

namespace rt::test {

struct MeanImage {
    int width = 0, height = 0;
    int batches = 0;                     // 0: an exact image (variance 0)
    std::vector<double> mean;            // 3 per pixel, row 0 = top
    std::vector<double> varianceOfMean;  // 3 per pixel
};

// The mean of K >= 2 films of one size, rendered with independent samples, and per
// pixel and channel the sample variance of the K pixel means divided by K.
inline MeanImage meanOfBatches(const std::vector<Film>& films) {
    REQUIRE(films.size() >= 2);
    MeanImage m;
    m.width = films[0].width();
    m.height = films[0].height();
    m.batches = int(films.size());
    const size_t values = size_t(m.width) * m.height * 3;
    std::vector<double> sum(values, 0.0), sum2(values, 0.0);
    for (const Film& f : films) {
        REQUIRE((f.width() == m.width && f.height() == m.height));
        for (size_t i = 0; i < values; ++i) {
            const uint32_t count = f.rawCounts()[i / 3];
            const double v = count ? double(f.rawSums()[i]) / (double(count) * Film::kScale) : 0.0;
            sum[i] += v;
            sum2[i] += v * v;
        }
    }
    const double k = double(m.batches);
    m.mean.resize(values);
    m.varianceOfMean.resize(values);
    for (size_t i = 0; i < values; ++i) {
        m.mean[i] = sum[i] / k;
        m.varianceOfMean[i] = std::max(0.0, (sum2[i] - sum[i] * sum[i] / k) / (k - 1.0)) / k;
    }
    return m;
}

// An analytic image: every pixel `rgb`, no variance.
inline MeanImage exactImage(int width, int height, const Spectrum& rgb) {
    MeanImage m;
    m.width = width;
    m.height = height;
    for (int i = 0; i < width * height; ++i)
        for (int c = 0; c < 3; ++c) m.mean.push_back(rgb[c]);
    m.varianceOfMean.assign(m.mean.size(), 0.0);
    return m;
}

// `batches` renders of the job, seeds job.seed, job.seed + 1, ...
inline std::vector<Film> renderBatches(const Scene& scene, RenderJob job, int batches) {
    std::vector<Film> films;
    const uint64_t firstSeed = job.seed;
    for (int k = 0; k < batches; ++k) {
        job.seed = firstSeed + uint64_t(k);
        films.push_back(renderScene(scene, job).film);
    }
    return films;
}

// The batches merged into one film of all their samples.
inline Film mergedFilm(const std::vector<Film>& films) {
    Film all = films.front();
    for (size_t k = 1; k < films.size(); ++k) all.merge(films[k]);
    return all;
}

namespace ztest_detail {

// Regularized incomplete beta function I_x(a, b), by its continued fraction (Numerical
// Recipes, 3rd ed., sec. 6.4, modified Lentz), using the symmetry I_x(a,b) = 1 - I_{1-x}(b,a)
// where the fraction converges slowly.
inline double incompleteBeta(double a, double b, double x) {
    if (x <= 0.0) return 0.0;
    if (x >= 1.0) return 1.0;
    if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - incompleteBeta(b, a, 1.0 - x);
    const double front =
        std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x)) / a;
    constexpr double kTiny = 1e-300;
    double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
    d = 1.0 / (std::fabs(d) < kTiny ? kTiny : d);
    double f = d;
    for (int m = 1; m <= 500; ++m) {
        for (int step = 0; step < 2; ++step) {
            const double num = step == 0 ? m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m))
                                         : -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
            d = 1.0 + num * d;
            d = 1.0 / (std::fabs(d) < kTiny ? kTiny : d);
            c = 1.0 + num / c;
            if (std::fabs(c) < kTiny) c = kTiny;
            f *= c * d;
            if (step == 1 && std::fabs(c * d - 1.0) < 1e-15) return front * f;
        }
    }
    return front * f;
}

}  // namespace ztest_detail

// Two-sided p-value of Student's t with nu degrees of freedom: P(|T| >= |t|).
inline double studentTwoSidedP(double t, double nu) {
    return ztest_detail::incompleteBeta(0.5 * nu, 0.5, nu / (nu + t * t));
}

// The smallest k with P(X > k) <= alpha for X ~ Binomial(n, p).
inline int binomialUpperLimit(int n, double p, double alpha) {
    double tail = 1.0;  // P(X > k - 1) = P(X >= k)
    for (int k = 0; k <= n; ++k) {
        const double pmf = std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) +
                                    k * std::log(p) + (n - k) * std::log1p(-p));
        tail -= pmf;  // now P(X > k)
        if (tail <= alpha) return k;
    }
    return n;
}

struct ZTestOptions {
    double alpha = 1e-3;             // false alarm rate of each check when its assumptions hold
    double pixelAlpha = 0.05;        // level of the per-pixel tests that are counted
    double outlierFraction = 0.002;  // pixels allowed below the Sidak level, as a share of all
};

struct ZTestResult {
    int pixels = 0;
    int rejected = 0, rejectedLimit = 0;  // pixels with p < pixelAlpha, and the most allowed
    int outliers = 0, outlierLimit = 0;   // pixels with p < sidakLevel, and the most allowed
    double sidakLevel = 0.0;
    // The pixel with the smallest p-value, its worst channel, both means and the sigma.
    double worstP = 1.0;
    int worstX = -1, worstY = -1, worstChannel = -1;
    double worstImage = 0.0, worstReference = 0.0, worstSigma = 0.0;

    bool pass() const { return rejected <= rejectedLimit && outliers <= outlierLimit; }
    std::string describe() const {
        std::ostringstream s;
        s << rejected << " of " << pixels << " pixels rejected at the per-pixel level (at most " << rejectedLimit
          << " allowed), " << outliers << " below the Sidak level " << sidakLevel << " (at most " << outlierLimit
          << "); worst pixel (" << worstX << ", " << worstY << ") channel " << worstChannel << ": " << worstImage
          << " vs reference " << worstReference << ", sigma " << worstSigma << ", p " << worstP;
        return s.str();
    }
};

inline ZTestResult zTest(const MeanImage& image, const MeanImage& reference, const ZTestOptions& o = {}) {
    REQUIRE((image.width == reference.width && image.height == reference.height));
    REQUIRE(image.batches >= 2);
    ZTestResult r;
    r.pixels = image.width * image.height;
    r.sidakLevel = -std::expm1(std::log1p(-o.alpha) / r.pixels);
    r.rejectedLimit = binomialUpperLimit(r.pixels, o.pixelAlpha, o.alpha);
    r.outlierLimit = int(o.outlierFraction * r.pixels);
    for (int i = 0; i < r.pixels; ++i) {
        double pMin = 1.0;
        int worstChannel = 0;
        for (int c = 0; c < 3; ++c) {
            const size_t k = 3 * size_t(i) + c;
            const double vA = image.varianceOfMean[k], vB = reference.varianceOfMean[k];
            const double d = image.mean[k] - reference.mean[k], v = vA + vB;
            double p;
            if (v > 0.0) {
                // Welch-Satterthwaite; an exact reference contributes no term.
                double den = vA * vA / (image.batches - 1.0);
                if (reference.batches > 1) den += vB * vB / (reference.batches - 1.0);
                p = studentTwoSidedP(d / std::sqrt(v), v * v / den);
            } else {
                // Both constant (a light seen directly, the black background): equal up
                // to the film's fixed-point rounding, or not at all.
                p = std::fabs(d) <= 1e-7 + 1e-6 * std::fabs(reference.mean[k]) ? 1.0 : 0.0;
            }
            if (p < pMin) {
                pMin = p;
                worstChannel = c;
            }
        }
        const double pixelP = -std::expm1(3.0 * std::log1p(-pMin));  // Sidak over the 3 channels
        r.rejected += pixelP < o.pixelAlpha;
        r.outliers += pixelP < r.sidakLevel;
        if (pixelP < r.worstP || r.worstX < 0) {
            const size_t k = 3 * size_t(i) + worstChannel;
            r.worstP = pixelP;
            r.worstX = i % image.width;
            r.worstY = i / image.width;
            r.worstChannel = worstChannel;
            r.worstImage = image.mean[k];
            r.worstReference = reference.mean[k];
            r.worstSigma = std::sqrt(image.varianceOfMean[k] + reference.varianceOfMean[k]);
        }
    }
    return r;
}

// CHECKs that image converges to reference (see the top of this file), printing the
// counts and the worst pixel when it does not.
inline void checkImagesAgree(const MeanImage& image, const MeanImage& reference, const std::string& what,
                             const ZTestOptions& o = {}) {
    const ZTestResult r = zTest(image, reference, o);
    INFO(what << ": " << r.describe());
    CHECK(r.pass());
}

// Two scenes that must give the same image within the noise: 16 batches of each (seeds
// from job.seed for a, from otherSeed for b), compared per quadrant and per pixel.
inline void checkScenesAgree(const Scene& a, const Scene& b, RenderJob job, uint64_t otherSeed,
                             const std::string& what) {
    const std::vector<Film> filmsA = renderBatches(a, job, 16);
    job.seed = otherSeed;
    const std::vector<Film> filmsB = renderBatches(b, job, 16);
    checkQuadrantsAgree(mergedFilm(filmsA), mergedFilm(filmsB), what);
    checkImagesAgree(meanOfBatches(filmsB), meanOfBatches(filmsA), what + ", per pixel");
}

}  // namespace rt::test
