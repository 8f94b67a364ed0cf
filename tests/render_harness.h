// Renders a scene in-process for the end-to-end tests, and the statistics those
// tests compare with.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "integrator/integrator.h"
#include "light/light_set.h"
#include "platform/threads.h"
#include "render/renderer.h"

namespace rt::test {

struct RenderJob {
    std::string integrator = "pt-mis";
    IntegratorSettings integratorSettings;
    int spp = 16;
    uint64_t seed = 1;
    int threads = 1;
    int tile = 16;
    LightSelection lightSelection = LightSelection::Power;
    std::vector<Film>* bounceFilms = nullptr;  // optional per-bounce split
};

struct Rendered {
    Film film;
    RenderStats stats;
};

inline Rendered renderScene(const Scene& scene, const RenderJob& job) {
    const std::unique_ptr<Accel> accel = buildAccel(scene);
    const LightSet lights(scene, job.lightSelection);
    const SceneView view{scene, *accel, lights};
    const std::unique_ptr<Integrator> integrator = makeIntegrator(job.integrator, view, job.integratorSettings);
    platform::setThreadCount(job.threads);
    RenderSettings settings;
    settings.spp = job.spp;
    settings.seed = job.seed;
    settings.tileSize = job.tile;
    settings.bounceFilms = job.bounceFilms;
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

}  // namespace rt::test
