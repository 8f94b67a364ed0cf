#include "render/renderer.h"

#include <algorithm>
#include <vector>

#include "platform/signals.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "render/camera.h"

namespace rt {

namespace {

// Per-worker counters on their own cache line, summed once after the render.
struct alignas(64) WorkerCounters {
    PathCounters path;
    FilmCounters film;
};

struct Tiling {
    int size, columns, rows;
    int count() const { return columns * rows; }
};

void renderTile(const Tiling& tiling, int tile, int firstSample, int endSample, const CameraRays& camera,
                const Integrator& integrator, const RenderSettings& settings, Film& film, WorkerCounters& counters) {
    Spectrum bounces[kMaxBounceImages];
    const int bounceSlots = settings.bounceFilms ? int(settings.bounceFilms->size()) : 0;
    if (bounceSlots) {
        counters.path.bounceRadiance = bounces;
        counters.path.bounceSlots = bounceSlots;
    }
    const int x0 = (tile % tiling.columns) * tiling.size;
    const int y0 = (tile / tiling.columns) * tiling.size;
    const int x1 = std::min(x0 + tiling.size, film.width());
    const int y1 = std::min(y0 + tiling.size, film.height());
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const uint64_t pixel = uint64_t(y) * film.width() + x;
            for (int s = firstSample; s < endSample; ++s) {
                Sampler sampler(settings.sampler, settings.seed, pixel, uint64_t(s));
                // Box filter: the pixel's own square, uniformly.
                const Vec2 jitter = sampler.next2D();
                const Vec2 lens = sampler.next2D();
                const Ray ray = camera.generate(float(x) + jitter.x, float(y) + jitter.y, lens);
                std::fill(bounces, bounces + bounceSlots, Spectrum(0.0f));
                film.addSample(x, y, integrator.Li(ray, sampler, counters.path), counters.film);
                FilmCounters uncounted;  // the image's own samples are the ones reported
                for (int k = 0; k < bounceSlots; ++k)
                    (*settings.bounceFilms)[k].addSample(x, y, bounces[k], uncounted);
            }
        }
    }
    counters.path.bounceRadiance = nullptr;
    counters.path.bounceSlots = 0;
}

}  // namespace

RenderStats render(const SceneView& view, const Integrator& integrator, const RenderSettings& settings,
                   Film& film, const ProgressFn& progress) {
    const CameraRays camera(view.scene.camera);
    const int tileSize = std::max(1, settings.tileSize);
    const Tiling tiling{tileSize, (film.width() + tileSize - 1) / tileSize,
                        (film.height() + tileSize - 1) / tileSize};
    const int threads = platform::threadCount();
    std::vector<WorkerCounters> counters(threads);

    const bool timed = settings.timeSeconds > 0.0;
    const int target = timed ? 0 : settings.spp;
    const int first = settings.firstSample;
    int done = first;
    platform::Timer timer;
    // Passes grow 1, 2, 4, ... samples (at most 16) so progress is seen early and a
    // pass stays short enough to stop at; with a time budget every pass is one sample.
    int passSize = 1;
    while (timed ? (done == first || timer.seconds() < settings.timeSeconds) : done < target) {
        const int end = timed ? done + 1 : std::min(target, done + passSize);
        platform::parallelFor(tiling.count(), [&](int tile, int worker) {
            renderTile(tiling, tile, done, end, camera, integrator, settings, film, counters[worker]);
        });
        done = end;
        passSize = std::min(passSize * 2, 16);
        if (progress) progress(done, timed ? 0 : target, timer.seconds());
        // SIGINT/SIGTERM: stop at a pass boundary, so every pixel has the same count.
        if (platform::stopRequested()) break;
    }

    RenderStats stats;
    stats.width = film.width();
    stats.height = film.height();
    stats.spp = int(film.sampleCount(0, 0));
    stats.firstSample = first;
    stats.endSample = done;
    stats.seconds = timer.seconds();
    stats.paths = uint64_t(done - first) * uint64_t(film.width()) * film.height();
    stats.threads = threads;
    stats.stopped = platform::stopRequested();
    for (const WorkerCounters& c : counters) {
        stats.rays += c.path.rays;
        stats.lengthCapped += c.path.lengthCapped;
        stats.dropped += c.film.dropped;
        stats.saturated += c.film.saturated;
    }
    return stats;
}

}  // namespace rt
