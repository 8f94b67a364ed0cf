#include "render/renderer.h"

#include <algorithm>
#include <optional>
#include <vector>

#include "core/rng.h"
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

// Pixel blocks traced as one packet: lane i is pixel (i % 4, i / 4) of the block.
constexpr int kBlockSide = 4;
static_assert(kBlockSide * kBlockSide == kPacketSize, "one packet lane per pixel of a block");

// One sample of one pixel: its sampler, camera ray and film dither key. The
// sampler's first draws place the ray, the rest are the integrator's.
struct PixelSample {
    Sampler sampler;
    Ray ray;
    uint64_t key;  // the film's dither

    PixelSample(const CameraRays& camera, const RenderSettings& settings, int x, int y, int width, int s)
        : sampler(settings.sampler, settings.seed, uint64_t(y) * width + x, uint64_t(s)),
          key(hashKey(settings.seed, uint64_t(y) * width + x, uint64_t(s))) {
        // Box filter: the pixel's own square, uniformly.
        const Vec2 jitter = sampler.next2D();
        Vec2 lens(0.0f);
        if (camera.hasLens()) lens = sampler.next2D();
        else sampler.skip2D();  // the same draws after it either way
        ray = camera.generate(float(x) + jitter.x, float(y) + jitter.y, lens);
    }
};

// What a tile's samples go through: integrator, films and the worker's counters.
struct TileContext {
    const Integrator& integrator;
    const RenderSettings& settings;
    Film& film;
    WorkerCounters& counters;
    Spectrum* bounces;  // the sample's per-bounce radiance, bounceSlots entries
    int bounceSlots;

    // Adds Li of one sample to the films; first: its camera ray's hit when traced ahead.
    void addSample(int x, int y, PixelSample& sample, const TracedHit* first) const {
        std::fill(bounces, bounces + bounceSlots, Spectrum(0.0f));
        const Spectrum L = first ? integrator.LiTraced(sample.ray, *first, sample.sampler, counters.path)
                                 : integrator.Li(sample.ray, sample.sampler, counters.path);
        film.addSample(x, y, L, sample.key, counters.film);
        FilmCounters uncounted;  // the image's own samples are the ones reported
        for (int k = 0; k < bounceSlots; ++k)
            (*settings.bounceFilms)[k].addSample(x, y, bounces[k], sample.key, uncounted);
    }
};

// Samples [firstSample, endSample) of the pixels [x0, x1) x [y0, y1) of one block
// (at most 4x4), the camera rays of each sample index traced as one packet. Every
// pixel gets its samples in the same order as one ray at a time, so the same film.
void renderBlockPackets(const TileContext& c, const CameraRays& camera, const Accel& accel, int x0, int y0, int x1,
                        int y1, int firstSample, int endSample) {
    PacketMask active = 0;
    for (int lane = 0; lane < kPacketSize; ++lane) {
        if (x0 + lane % kBlockSide < x1 && y0 + lane / kBlockSide < y1) active |= 1u << lane;
    }
    for (int s = firstSample; s < endSample; ++s) {
        std::optional<PixelSample> samples[kPacketSize];
        RayPacket rays;
        for (int lane = 0; lane < kPacketSize; ++lane) {
            if (!(active >> lane & 1u)) continue;
            samples[lane].emplace(camera, c.settings, x0 + lane % kBlockSide, y0 + lane / kBlockSide, c.film.width(),
                                  s);
            rays.set(lane, samples[lane]->ray);
        }
        HitPacket hits;
        const PacketMask found = accel.intersectPacket(rays, active, hits);
        for (int lane = 0; lane < kPacketSize; ++lane) {
            if (!(active >> lane & 1u)) continue;
            ++c.counters.path.rays;  // the camera ray, traced here
            TracedHit first;
            first.found = found >> lane & 1u;
            if (first.found) first.hit = hits.hit(lane);
            c.addSample(x0 + lane % kBlockSide, y0 + lane / kBlockSide, *samples[lane], &first);
        }
    }
}

void renderTile(const Tiling& tiling, int tile, int firstSample, int endSample, const CameraRays& camera,
                const SceneView& view, const Integrator& integrator, const RenderSettings& settings, Film& film,
                WorkerCounters& counters) {
    Spectrum bounces[kMaxBounceImages];
    const int bounceSlots = settings.bounceFilms ? int(settings.bounceFilms->size()) : 0;
    if (bounceSlots) {
        counters.path.bounceRadiance = bounces;
        counters.path.bounceSlots = bounceSlots;
    }
    const TileContext context{integrator, settings, film, counters, bounces, bounceSlots};
    const int x0 = (tile % tiling.columns) * tiling.size;
    const int y0 = (tile / tiling.columns) * tiling.size;
    const int x1 = std::min(x0 + tiling.size, film.width());
    const int y1 = std::min(y0 + tiling.size, film.height());
    if (settings.cameraPackets && integrator.usesTracedHits()) {
        for (int by = y0; by < y1; by += kBlockSide) {
            for (int bx = x0; bx < x1; bx += kBlockSide) {
                renderBlockPackets(context, camera, view.accel, bx, by, std::min(bx + kBlockSide, x1),
                                   std::min(by + kBlockSide, y1), firstSample, endSample);
            }
        }
    } else {
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                for (int s = firstSample; s < endSample; ++s) {
                    PixelSample sample(camera, settings, x, y, film.width(), s);
                    context.addSample(x, y, sample, nullptr);
                }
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
            renderTile(tiling, tile, done, end, camera, view, integrator, settings, film, counters[worker]);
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
