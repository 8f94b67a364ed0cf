// End-to-end tests of the path tracer: analytic answers (white furnace), agreement
// of independent estimators, and bit-exact determinism.
#include <doctest/doctest.h>

#include <cstring>

#include "integrator/path.h"
#include "render_harness.h"
#include "scene/builtin.h"

namespace rt {
namespace {

// Camera at the centre of a closed sphere (or box) whose inside is diffuse with
// albedo rho and emits Le: every ray sees L = Le / (1 - rho) (the Neumann series
// of a constant, lecture sec. 4).
Scene furnaceSphere(float rho, float Le) {
    Scene s;
    s.name = "furnace";
    Material m;
    m.kd = Spectrum(rho);
    m.ke = Spectrum(Le);
    m.twoSidedEmission = true;
    s.addMaterial(m);
    s.spheres.push_back({Vec3(0.0f), 1.0f, 0});
    s.camera.eye = Vec3(0.0f);
    s.camera.forward = Vec3(0.0f, 0.0f, 1.0f);
    s.camera.vfovDegrees = 90.0f;
    s.camera.width = s.camera.height = 16;
    s.cameraSet = true;
    return s;
}

// The same furnace built of triangles: a closed cube around the camera.
Scene furnaceBox(float rho, float Le) {
    Scene s = furnaceSphere(rho, Le);
    s.spheres.clear();
    for (int i = 0; i < 8; ++i)
        s.positions.push_back(Vec3(i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f));
    const uint32_t faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& f : faces) {
        s.addTriangle({{f[0], f[1], f[2]}});
        s.addTriangle({{f[0], f[2], f[3]}});
    }
    return s;
}

void checkFurnace(const Scene& scene, const std::string& integrator, float rho, float Le, int spp) {
    test::RenderJob job;
    job.integrator = integrator;
    job.spp = spp;
    const test::Rendered r = test::renderScene(scene, job);
    const double expected = Le / (1.0 - rho);
    for (int c = 0; c < 3; ++c) {
        const test::MeanEstimate e = test::imageMean(r.film, c);
        INFO(integrator << " rho=" << rho << " channel " << c << ": " << e.mean << " +- " << e.standardError
                        << ", expected " << expected);
        // 5 standard errors: a false alarm about once in 2 million runs.
        CHECK(std::fabs(e.mean - expected) < 5.0 * e.standardError + 1e-6 * expected);
        CHECK(e.standardError < 0.05 * expected);  // the check above must have power
    }
    CHECK(r.stats.dropped == 0);
}

TEST_CASE("white furnace: radiance Le / (1 - rho) for every estimator") {
    for (float rho : {0.5f, 0.9f}) {
        for (const char* integrator : {"pt-mis", "pt-nee", "pt-bsdf"}) {
            checkFurnace(furnaceSphere(rho, 1.0f), integrator, rho, 1.0f, 32);
            checkFurnace(furnaceBox(rho, 0.5f), integrator, rho, 0.5f, 32);
        }
    }
}

TEST_CASE("white furnace with the power heuristic") {
    test::RenderJob job;
    job.integratorSettings.mis = MisHeuristic::Power;
    job.spp = 32;
    const test::Rendered r = test::renderScene(furnaceBox(0.9f, 1.0f), job);
    const test::MeanEstimate e = test::imageMean(r.film, 1);
    CHECK(std::fabs(e.mean - 10.0) < 5.0 * e.standardError);
}

TEST_CASE("max depth N gives the partial Neumann sum L_N") {
    // In the furnace, paths of at most N segments see Le (1 + rho + ... + rho^(N-1)).
    const float rho = 0.5f;
    for (int depth : {1, 2, 3}) {
        test::RenderJob job;
        job.integratorSettings.maxDepth = depth;
        job.spp = 32;
        const test::Rendered r = test::renderScene(furnaceSphere(rho, 1.0f), job);
        const double expected = (1.0 - std::pow(rho, depth)) / (1.0 - rho);
        const test::MeanEstimate e = test::imageMean(r.film, 0);
        INFO("depth " << depth << ": " << e.mean << " +- " << e.standardError << ", expected " << expected);
        CHECK(std::fabs(e.mean - expected) < 5.0 * e.standardError + 1e-6);
    }
}

Scene smallCornell(const char* name, int size) {
    Scene s;
    REQUIRE(makeBuiltinScene(name, s));
    s.camera.width = s.camera.height = size;
    return s;
}

// BSDF sampling only, light sampling only and their MIS combination are three
// unbiased estimators of the same image: their means must agree, per quadrant.
void checkEstimatorsAgree(const char* sceneName, int spp) {
    const Scene scene = smallCornell(sceneName, 32);
    std::vector<test::Rendered> images;
    for (const char* integrator : {"pt-mis", "pt-nee", "pt-bsdf"}) {
        test::RenderJob job;
        job.integrator = integrator;
        job.spp = spp;
        job.threads = 2;
        images.push_back(test::renderScene(scene, job));
    }
    for (int quadrant = 0; quadrant < 4; ++quadrant) {
        const int x0 = (quadrant & 1) * 16, y0 = (quadrant >> 1) * 16;
        for (int c = 0; c < 3; ++c) {
            const test::MeanEstimate ref = test::regionMean(images[0].film, c, x0, y0, x0 + 16, y0 + 16);
            for (size_t k = 1; k < images.size(); ++k) {
                const test::MeanEstimate e = test::regionMean(images[k].film, c, x0, y0, x0 + 16, y0 + 16);
                const double sigma = std::sqrt(sqr(float(ref.standardError)) + sqr(float(e.standardError)));
                INFO(sceneName << " quadrant " << quadrant << " channel " << c << ": mis " << ref.mean << " vs "
                               << k << ": " << e.mean << " (sigma " << sigma << ")");
                CHECK(std::fabs(ref.mean - e.mean) < 5.0 * sigma + 1e-7);
            }
        }
    }
}

TEST_CASE("estimator consistency: BSDF-only, light-only and MIS agree") {
    checkEstimatorsAgree("cornell", 64);
    checkEstimatorsAgree("cornell-area-spheres", 64);
}

bool sameFilm(const Film& a, const Film& b) {
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            if (std::memcmp(a.sums(x, y), b.sums(x, y), 3 * sizeof(uint64_t)) != 0 ||
                a.sampleCount(x, y) != b.sampleCount(x, y))
                return false;
    return true;
}

TEST_CASE("determinism: the same image for any thread count and tile size") {
    const Scene scene = smallCornell("cornell-area-spheres", 40);
    test::RenderJob job;
    job.spp = 4;
    const test::Rendered one = test::renderScene(scene, job);
    job.threads = 2;
    const test::Rendered two = test::renderScene(scene, job);
    job.tile = 7;
    job.threads = 3;
    const test::Rendered odd = test::renderScene(scene, job);
    CHECK(sameFilm(one.film, two.film));
    CHECK(sameFilm(one.film, odd.film));
    job.seed = 2;
    const test::Rendered otherSeed = test::renderScene(scene, job);
    CHECK_FALSE(sameFilm(one.film, otherSeed.film));
}

TEST_CASE("film: fixed point rounds, saturates and drops non-finite samples") {
    Film film(2, 1);
    FilmCounters counters;
    film.addSample(0, 0, Spectrum(0.25f, 1.0f, 3.0f), counters);
    film.addSample(0, 0, Spectrum(0.25f, 1.0f, 3.0f), counters);
    film.addSample(1, 0, Spectrum(std::nanf(""), 1.0f, 1.0f), counters);
    film.addSample(1, 0, Spectrum(1e30f, 1.0f, 1.0f), counters);
    film.addSample(1, 0, Spectrum(1e30f, 1.0f, 1.0f), counters);
    const std::vector<float> rgb = film.resolve();
    CHECK(rgb[0] == 0.25f);
    CHECK(rgb[1] == 1.0f);
    CHECK(rgb[2] == 3.0f);
    CHECK(counters.dropped == 1);
    CHECK(counters.saturated == 2);
    CHECK(film.sampleCount(1, 0) == 3);
    CHECK(film.sums(1, 0)[0] == (uint64_t(1) << 63));  // clamped, never wrapped
    CHECK(rgb[4] == doctest::Approx(2.0 / 3.0));
}

}  // namespace
}  // namespace rt
