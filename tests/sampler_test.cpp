// The samplers: values keyed by (seed, pixel, sample, dimension) alone (pbrt-v4
// samplers_test.cpp, ConsistentValues), the (0,2)-sequence property of the scrambled
// Sobol pairs, uniformity, no correlation between dimensions, the integration gain,
// and unbiased images.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "core/sampler.h"
#include "tests/chi_square.h"
#include "tests/render_harness.h"

using namespace rt;

namespace {

constexpr SamplerKind kKinds[] = {SamplerKind::Independent, SamplerKind::Sobol};

// Pair `pair` (the draw after `pair` earlier ones) of samples [0, n) of one pixel.
std::vector<Vec2> pairPoints(SamplerKind kind, uint64_t seed, uint64_t pixel, int pair, int n) {
    std::vector<Vec2> points;
    for (int s = 0; s < n; ++s) {
        Sampler sampler(kind, seed, pixel, uint64_t(s));
        for (int d = 0; d < pair; ++d) sampler.next2D();
        points.push_back(sampler.next2D());
    }
    return points;
}

// A fixed mix of 1D and 2D draws, flattened.
std::vector<float> drawMix(SamplerKind kind, uint64_t seed, uint64_t pixel, uint64_t sample) {
    Sampler sampler(kind, seed, pixel, sample);
    std::vector<float> v;
    for (int d = 0; d < 12; ++d) {
        if (d % 3 == 1) {
            v.push_back(sampler.next1D());
        } else {
            const Vec2 u = sampler.next2D();
            v.push_back(u.x);
            v.push_back(u.y);
        }
    }
    return v;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
    const double n = double(a.size());
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        sa += a[i];
        sb += b[i];
        saa += a[i] * a[i];
        sbb += b[i] * b[i];
        sab += a[i] * b[i];
    }
    const double cov = sab / n - sa / n * (sb / n);
    return cov / std::sqrt((saa / n - sa / n * (sa / n)) * (sbb / n - sb / n * (sb / n)));
}

// Root-mean-square error, over `pixels` independent pixels, of the n-sample estimate of
// the integral of f over the unit square from draw `pair`.
template <class F>
double integrationRmse(SamplerKind kind, int pair, int n, int pixels, F f, double exact) {
    double sum2 = 0.0;
    for (int p = 0; p < pixels; ++p) {
        double sum = 0.0;
        for (const Vec2& u : pairPoints(kind, 5, uint64_t(p), pair, n)) sum += f(double(u.x), double(u.y));
        sum2 += (sum / n - exact) * (sum / n - exact);
    }
    return std::sqrt(sum2 / pixels);
}

}  // namespace

TEST_CASE("sampler: values depend only on (seed, pixel, sample, dimension)") {
    for (SamplerKind kind : kKinds) {
        INFO(samplerName(kind));
        const std::vector<float> before = drawMix(kind, 7, 1234, 5);
        for (uint64_t p = 0; p < 64; ++p) drawMix(kind, 7, p, p % 9);  // other pixels' work in between
        CHECK(drawMix(kind, 7, 1234, 5) == before);
        CHECK(drawMix(kind, 8, 1234, 5) != before);
        CHECK(drawMix(kind, 7, 1235, 5) != before);
        CHECK(drawMix(kind, 7, 1234, 6) != before);
        for (float v : before) CHECK((v >= 0.0f && v < 1.0f));
    }
    // Sobol: draw d is pair d whichever call makes it; next1D is the pair's first value.
    for (uint64_t s = 0; s < 16; ++s) {
        Sampler a(SamplerKind::Sobol, 3, 77, s), b(SamplerKind::Sobol, 3, 77, s);
        for (int d = 0; d < 8; ++d) {
            const float x = d % 2 ? a.next1D() : a.next2D().x;
            CHECK(x == b.next2D().x);
        }
    }
}

TEST_CASE("sobol: unscrambled dimensions 0 and 1 are the Sobol sequence") {
    // The first points of Sobol's two dimensions, by hand (direction numbers 1/2, 1/4, ...
    // and 1/2, 3/4, 5/8, ...): (0,0), (1/2,1/2), (1/4,3/4), (3/4,1/4), (1/8,5/8).
    const double x[] = {0, 0.5, 0.25, 0.75, 0.125}, y[] = {0, 0.5, 0.75, 0.25, 0.625};
    for (uint32_t i = 0; i < 5; ++i) {
        CHECK(sobol::dimension0(i) * 0x1p-32 == x[i]);
        CHECK(sobol::dimension1(i) * 0x1p-32 == y[i]);
    }
    CHECK(sobol::reverseBits(1u) == 0x80000000u);
    CHECK(sobol::reverseBits(0x12345678u) == 0x1e6a2c48u);
    static_assert(sobol::reverseBits(0x12345678u) == 0x1e6a2c48u, "the constant-expression form");
    // The byte tables against the matrix product column by column, and the shortcut
    // for scrambled dimensions 0 and 1 against their definition.
    Rng rng(1, 2, 3);
    for (int n = 0; n < 1000; ++n) {
        const uint32_t i = rng.nextU32(), seed = rng.nextU32();
        uint32_t product = 0, column = 0x80000000u;
        for (int j = 0; j < 32; ++j, column ^= column >> 1)
            if ((i >> j) & 1u) product ^= column;
        CHECK(sobol::dimension1(i) == product);
        uint32_t reversed = 0;  // the run-time reversal (an instruction on some targets) bit by bit
        for (int j = 0; j < 32; ++j) reversed |= ((i >> j) & 1u) << (31 - j);
        CHECK(sobol::reverseBits(i) == reversed);
        CHECK(sobol::scrambledDimension0(i, seed) == sobol::nestedUniformScramble(sobol::dimension0(i), seed));
        CHECK(sobol::scrambledDimension1(i, seed) == sobol::nestedUniformScramble(sobol::dimension1(i), seed));
    }
    // A nested uniform scramble is a bijection that keeps every prefix of leading bits
    // a function of the same prefix: intervals [j 2^-k, (j+1) 2^-k) map onto such intervals.
    for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
        std::vector<bool> hit(1 << 12, false);
        for (uint32_t top = 0; top < (1u << 12); ++top) {
            const uint32_t a = sobol::nestedUniformScramble(top << 20, seed) >> 20;
            const uint32_t b = sobol::nestedUniformScramble((top << 20) | 0xfffffu, seed) >> 20;
            CHECK(a == b);
            hit[a] = true;
        }
        for (bool h : hit) CHECK(h);
    }
}

TEST_CASE("sobol: the first 2^k samples of every pair fill every elementary interval of area 2^-k") {
    constexpr int kMaxLog = 10;
    for (uint64_t seed : {0ull, 3ull}) {
        for (uint64_t pixel : {0ull, 1ull, 99991ull}) {
            for (int pair : {0, 1, 2, 7}) {
                const std::vector<Vec2> points = pairPoints(SamplerKind::Sobol, seed, pixel, pair, 1 << kMaxLog);
                for (int k = 0; k <= kMaxLog; ++k) {
                    for (int a = 0; a <= k; ++a) {
                        // Cells 2^-a wide and 2^-(k-a) high: exactly one point each.
                        std::vector<int> count(size_t(1) << k, 0);
                        for (int i = 0; i < (1 << k); ++i) {
                            const int cx = int(points[i].x * float(1 << a));
                            const int cy = int(points[i].y * float(1 << (k - a)));
                            ++count[(size_t(cy) << a) | size_t(cx)];
                        }
                        int empty = 0;
                        for (int c : count) empty += c == 0;
                        INFO("seed " << seed << " pixel " << pixel << " pair " << pair << ": 2^" << k
                                     << " samples, cells 2^-" << a << " x 2^-" << k - a);
                        CHECK(empty == 0);
                    }
                }
            }
        }
    }
}

TEST_CASE("samplers: uniform across pixels and within a pixel (chi-square)") {
    const int kTests = 2 * 2 * 3;
    const double alpha = test::sidakAlpha(0.01, kTests);
    for (SamplerKind kind : kKinds) {
        for (int pair : {0, 3, 9}) {
            // One sample (index 5) of 8192 pixels, and 3000 samples of one pixel (not a power of two).
            std::vector<Vec2> acrossPixels;
            for (uint64_t p = 0; p < 8192; ++p) acrossPixels.push_back(pairPoints(kind, 11, p, pair, 6).back());
            for (const std::vector<Vec2>& points : {acrossPixels, pairPoints(kind, 11, 42, pair, 3000)}) {
                constexpr int kRes = 16;
                std::vector<double> observed(kRes * kRes, 0.0);
                for (const Vec2& u : points) observed[int(u.y * kRes) * kRes + int(u.x * kRes)] += 1.0;
                const std::vector<double> expected(kRes * kRes, double(points.size()) / (kRes * kRes));
                const test::ChiSquareResult r = test::chiSquare(observed, expected);
                INFO(samplerName(kind) << " pair " << pair << ", " << points.size() << " points: " << r.describe());
                CHECK(r.passes(alpha));
            }
        }
    }
}

TEST_CASE("samplers: different dimensions are uncorrelated") {
    // Under independence the sample correlation of N pairs is about normal with standard
    // deviation 1/sqrt(N); 5/sqrt(N) is a false alarm about once in 1.7 million per check.
    constexpr int kN = 4096;
    const double bound = 5.0 / std::sqrt(double(kN));
    for (SamplerKind kind : kKinds) {
        // Every coordinate of pairs 0..5 of one pixel, and pair 2 of the next pixel.
        std::vector<std::vector<double>> columns(14);
        for (int s = 0; s < kN; ++s) {
            Sampler sampler(kind, 1, 500, uint64_t(s)), neighbour(kind, 1, 501, uint64_t(s));
            for (int d = 0; d < 6; ++d) {
                const Vec2 u = sampler.next2D();
                columns[2 * d].push_back(u.x);
                columns[2 * d + 1].push_back(u.y);
            }
            neighbour.next2D();
            neighbour.next2D();
            const Vec2 u = neighbour.next2D();
            columns[12].push_back(u.x);
            columns[13].push_back(u.y);
        }
        for (size_t i = 0; i < columns.size(); ++i)
            for (size_t j = i + 1; j < columns.size(); ++j) {
                const double rho = correlation(columns[i], columns[j]);
                INFO(samplerName(kind) << ": coordinates " << i << " and " << j << ", correlation " << rho);
                CHECK(std::fabs(rho) < bound);
            }
    }
}

TEST_CASE("sobol: far smaller integration error than independent samples at 1024 samples") {
    constexpr int kPixels = 64;
    const double e = std::exp(1.0), quarterPi = std::atan(1.0);
    // Smooth: exp(x + y), integral (e - 1)^2. Discontinuous (like visibility): the
    // quarter disk x^2 + y^2 < 1, area pi / 4.
    auto smooth = [](double x, double y) { return std::exp(x + y); };
    auto disk = [](double x, double y) { return x * x + y * y < 1.0 ? 1.0 : 0.0; };
    for (int pair : {0, 5}) {
        const double independent = integrationRmse(SamplerKind::Independent, pair, 1024, kPixels, smooth, (e - 1) * (e - 1));
        const double sobol = integrationRmse(SamplerKind::Sobol, pair, 1024, kPixels, smooth, (e - 1) * (e - 1));
        INFO("pair " << pair << ", smooth: RMSE independent " << independent << ", sobol " << sobol);
        CHECK(sobol < 0.02 * independent);
        const double independentDisk = integrationRmse(SamplerKind::Independent, pair, 1024, kPixels, disk, quarterPi);
        const double sobolDisk = integrationRmse(SamplerKind::Sobol, pair, 1024, kPixels, disk, quarterPi);
        INFO("pair " << pair << ", disk: RMSE independent " << independentDisk << ", sobol " << sobolDisk);
        CHECK(sobolDisk < 0.5 * independentDisk);
    }
    // Between powers of two the nets are incomplete, the gain smaller but still there.
    const double independent = integrationRmse(SamplerKind::Independent, 0, 1000, kPixels, smooth, (e - 1) * (e - 1));
    const double sobol = integrationRmse(SamplerKind::Sobol, 0, 1000, kPixels, smooth, (e - 1) * (e - 1));
    INFO("1000 samples, smooth: RMSE independent " << independent << ", sobol " << sobol);
    CHECK(sobol < 0.2 * independent);
}

TEST_CASE("sobol: unbiased images (furnace answer, agreement with independent samples)") {
    test::RenderJob job;
    job.sampler = SamplerKind::Sobol;
    job.spp = 32;
    const test::Rendered furnace = test::renderScene(test::furnaceSphere(0.8f, 1.0f), job);
    for (int c = 0; c < 3; ++c) {
        const test::MeanEstimate m = test::imageMean(furnace.film, c);
        INFO("furnace channel " << c << ": " << m.mean << " +- " << m.standardError << ", expected 5");
        CHECK(std::fabs(m.mean - 5.0) < 5.0 * m.standardError + 1e-5);
        CHECK(m.standardError < 0.05 * 5.0);
    }

    const Scene scene = test::builtinScene("cornell-mirror-area", 32);
    job.spp = 64;
    const test::Rendered sobol = test::renderScene(scene, job);
    job.threads = 2;
    job.tile = 7;
    const test::Rendered sobolOtherTiles = test::renderScene(scene, job);
    CHECK(sobol.film.rawSums() == sobolOtherTiles.film.rawSums());
    job.sampler = SamplerKind::Independent;
    const test::Rendered independent = test::renderScene(scene, job);
    CHECK(sobol.film.rawSums() != independent.film.rawSums());
    test::checkQuadrantsAgree(independent.film, sobol.film, "cornell-mirror-area, sobol vs independent");
}
