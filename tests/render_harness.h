// Renders a scene in-process for the end-to-end tests, the statistics those tests
// compare with, and the scenes and checks several of them share.
#pragma once
#include <doctest/doctest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "integrator/integrator.h"
#include "light/light_set.h"
#include "platform/threads.h"
#include "render/renderer.h"
#include "scene/furnace.h"
#include "scene/builtin.h"

namespace rt::test {

struct RenderJob {
    std::string integrator = "pt-mis";
    IntegratorSettings integratorSettings;
    int spp = 16;
    uint64_t seed = 1;
    SamplerKind sampler = SamplerKind::Independent;
    int edgeSamples = RenderSettings{}.edgeSamples;
    int threads = 1;
    int tile = 16;
    LightSelection lightSelection = LightSelection::Power;
    TriangleSampling triangleSampling = TriangleSampling::Adaptive;
    EnvironmentSampling environmentSampling = EnvironmentSampling::Importance;
    std::vector<Film>* bounceFilms = nullptr;  // optional per-bounce split
    std::optional<AccelLayout> layout;          // unset: defaultAccelLayout()
    bool cameraPackets = true;                  // RenderSettings::cameraPackets
};

struct Rendered {
    Film film;
    RenderStats stats;
};

inline Rendered renderScene(const Scene& scene, const RenderJob& job) {
    const std::unique_ptr<Accel> accel = job.layout ? buildAccel(scene, *job.layout) : buildAccel(scene);
    const LightSet lights(scene, job.lightSelection, job.triangleSampling, job.environmentSampling);
    const SceneView view{scene, *accel, lights};
    const std::unique_ptr<Integrator> integrator = makeIntegrator(job.integrator, view, job.integratorSettings);
    platform::setThreadCount(job.threads);
    RenderSettings settings;
    settings.spp = job.spp;
    settings.seed = job.seed;
    settings.sampler = job.sampler;
    settings.edgeSamples = job.edgeSamples;
    settings.tileSize = job.tile;
    settings.bounceFilms = job.bounceFilms;
    settings.cameraPackets = job.cameraPackets;
    Rendered r{Film(scene.camera.width, scene.camera.height), {}};
    r.stats = render(view, *integrator, settings, r.film, nullptr);
    return r;
}

// Mean of one channel over a pixel rectangle, with its standard error estimated
// from the spread of the pixel means (pixels are independent estimates).
struct MeanEstimate {
    double mean = 0.0;
    double standardError = 0.0;
};

inline MeanEstimate regionMean(const Film& film, int channel, int x0, int y0, int x1, int y1) {
    const std::vector<float> rgb = film.resolve();
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const double v = rgb[3 * (size_t(y) * film.width() + x) + channel];
            sum += v;
            sum2 += v * v;
            ++n;
        }
    MeanEstimate e;
    e.mean = sum / n;
    const double var = std::max(0.0, (sum2 - sum * sum / n) / (n - 1));
    e.standardError = std::sqrt(var / n);
    return e;
}

inline MeanEstimate imageMean(const Film& film, int channel) {
    return regionMean(film, channel, 0, 0, film.width(), film.height());
}

// Mean over a pixel rectangle of the per-pixel difference a - b, with its standard
// error from the spread of the differences. Pixels are independent, so this holds
// whether or not a and b share random numbers, and the image's own structure (which
// inflates the spread of either image alone) cancels.
inline MeanEstimate regionDifference(const Film& a, const Film& b, int channel, int x0, int y0, int x1, int y1) {
    const std::vector<float> rgbA = a.resolve();
    const std::vector<float> rgbB = b.resolve();
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const size_t i = 3 * (size_t(y) * a.width() + x) + channel;
            const double d = double(rgbA[i]) - double(rgbB[i]);
            sum += d;
            sum2 += d * d;
            ++n;
        }
    MeanEstimate e;
    e.mean = sum / n;
    const double var = std::max(0.0, (sum2 - sum * sum / n) / (n - 1));
    e.standardError = std::sqrt(var / n);
    return e;
}

// Two estimators of the same image: in each cell of a grid x grid split of the image and
// each channel, the mean difference is within 5 standard errors of zero (a false alarm
// about once in 2 million per check), plus a relative slack for floating-point rounding
// where both are deterministic. Finer grids catch errors confined to a small region.
inline void checkRegionsAgree(const Film& reference, const Film& other, const std::string& what, int grid,
                              double relativeSlack = 1e-5) {
    const int w = reference.width(), h = reference.height();
    for (int cell = 0; cell < grid * grid; ++cell) {
        const int x0 = (cell % grid) * w / grid, y0 = (cell / grid) * h / grid;
        const int x1 = (cell % grid + 1) * w / grid, y1 = (cell / grid + 1) * h / grid;
        for (int c = 0; c < 3; ++c) {
            const MeanEstimate ref = regionMean(reference, c, x0, y0, x1, y1);
            const MeanEstimate d = regionDifference(other, reference, c, x0, y0, x1, y1);
            INFO(what << ", cell " << cell << " of " << grid << "x" << grid << ", channel " << c << ": reference "
                      << ref.mean << ", other - reference " << d.mean << " (standard error " << d.standardError
                      << ")");
            CHECK(std::fabs(d.mean) < 5.0 * d.standardError + relativeSlack * std::fabs(ref.mean) + 1e-7);
        }
    }
}

inline void checkQuadrantsAgree(const Film& reference, const Film& other, const std::string& what,
                                double relativeSlack = 1e-5) {
    checkRegionsAgree(reference, other, what, 2, relativeSlack);
}

// A built-in scene at size x size pixels.
inline Scene builtinScene(const char* name, int size) {
    Scene s;
    REQUIRE(makeBuiltinScene(name, s));
    s.camera.width = s.camera.height = size;
    return s;
}

// Camera at the centre of a closed sphere (or box) whose inside is diffuse with
// albedo rho and emits Le: every ray sees L = Le / (1 - rho) (the Neumann series
// of a constant, lecture sec. 4).
inline Scene furnaceSphere(float rho, float Le) {
    Material m;
    m.kd = Spectrum(rho);
    m.ke = Spectrum(Le);
    return rt::furnaceSphere(m, 16);
}

// The same furnace built of triangles: a closed cube around the camera.
inline Scene furnaceBox(float rho, float Le) {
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

// Renders a furnace and checks that every channel's image mean is `expected` within
// 5 standard errors, and that the check has power (standard error < 5% of the answer).
inline void checkFurnaceMean(const Scene& scene, const std::string& integrator, double expected, int spp,
                             const IntegratorSettings& settings = {}) {
    RenderJob job;
    job.integrator = integrator;
    job.integratorSettings = settings;
    job.spp = spp;
    const Rendered r = renderScene(scene, job);
    for (int c = 0; c < 3; ++c) {
        const MeanEstimate e = imageMean(r.film, c);
        INFO(integrator << " on " << scene.name << ", channel " << c << ": " << e.mean << " +- "
                        << e.standardError << ", expected " << expected);
        CHECK(std::fabs(e.mean - expected) < 5.0 * e.standardError + 1e-6 * expected);
        CHECK(e.standardError < 0.05 * expected);
    }
    CHECK(r.stats.dropped == 0);
}

// Two unbiased estimates of the same image must agree in the mean of every quadrant
// and channel within 5 combined standard errors (a false alarm about once in 2
// million comparisons). Returns false (with the first difference in `why`) if not.
inline bool quadrantsAgree(const Film& a, const Film& b, std::string& why) {
    const int hw = a.width() / 2, hh = a.height() / 2;
    for (int quadrant = 0; quadrant < 4; ++quadrant) {
        const int x0 = (quadrant & 1) * hw, y0 = (quadrant >> 1) * hh;
        for (int c = 0; c < 3; ++c) {
            const MeanEstimate ea = regionMean(a, c, x0, y0, x0 + hw, y0 + hh);
            const MeanEstimate eb = regionMean(b, c, x0, y0, x0 + hw, y0 + hh);
            const double sigma = std::sqrt(ea.standardError * ea.standardError + eb.standardError * eb.standardError);
            if (!(std::fabs(ea.mean - eb.mean) < 5.0 * sigma + 1e-7)) {
                why = "quadrant " + std::to_string(quadrant) + " channel " + std::to_string(c) + ": " +
                      std::to_string(ea.mean) + " vs " + std::to_string(eb.mean) + " (sigma " +
                      std::to_string(sigma) + ")";
                return false;
            }
        }
    }
    return true;
}

}  // namespace rt::test
