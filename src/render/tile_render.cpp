#include "render/tile_render.h"

#include <algorithm>
#include <optional>

#include "core/rng.h"
#include "render/edge_samples.h"

namespace rt {

namespace {

// Pixel blocks traced as one packet: lane i is pixel (i % 4, i / 4) of the block.
constexpr int kBlockSide = 4;
static_assert(kBlockSide * kBlockSide == kPacketSize, "one packet lane per pixel of a block");

// One sample of one pixel: its sampler, camera ray and film dither key. The
// sampler's first draws place the ray, the rest are the integrator's.
struct PixelSample {
    uint64_t pixel;  // the pixel's index in the image
    int index;       // the sample's
    Sampler sampler;
    Ray ray;
    uint64_t key;  // the film's dither

    PixelSample(const CameraRays& camera, const RenderSettings& settings, int x, int y, int width, int s)
        : pixel(uint64_t(y) * width + x), index(s), sampler(settings.sampler, settings.seed, pixel, uint64_t(s)),
          key(hashKey(settings.seed, pixel, uint64_t(s))) {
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
    const Accel& accel;
    const EdgeSampler& edges;
    const RenderSettings& settings;
    Film& film;
    int filmRow0;  // the image row of the film's row 0
    WorkerCounters& counters;
    Spectrum* bounces;  // the sample's per-bounce radiance, bounceSlots entries
    int bounceSlots;

    // The first sample pixel (x, y) of the image still needs.
    int firstSampleOf(int x, int y, int firstSample) const {
        return std::max(firstSample, int(film.sampleCount(x, y - filmRow0)));
    }

    // Adds Li of one sample to the films; first: its camera ray's hit when traced ahead;
    // edge: the pixel is on an emitter's edge, and the emission its camera rays see comes
    // from the edge samples (render/edge_samples.h).
    void addSample(int x, int y, PixelSample& sample, const TracedHit* first, bool edge) const {
        std::fill(bounces, bounces + bounceSlots, Spectrum(0.0f));
        Spectrum L;
        if (edge) {
            TracedHit own;
            if (first) {
                own = *first;
            } else {
                ++counters.path.rays;
                own.found = accel.intersect(sample.ray, own.hit);
            }
            own.emissionElsewhere = true;
            L = integrator.LiTraced(sample.ray, own, sample.sampler, counters.path);
            const Spectrum seen = edges.seenEmission(x, y, sample.pixel, sample.index, counters.path);
            L += seen;
            if (bounceSlots) bounces[0] += seen;
        } else {
            L = first ? integrator.LiTraced(sample.ray, *first, sample.sampler, counters.path)
                      : integrator.Li(sample.ray, sample.sampler, counters.path);
        }
        film.addSample(x, y - filmRow0, L, sample.key, counters.film);
        ++counters.paths;
        FilmCounters uncounted;  // the image's own samples are the ones reported
        for (int k = 0; k < bounceSlots; ++k)
            (*settings.bounceFilms)[k].addSample(x, y, bounces[k], sample.key, uncounted);
    }
};

// Samples [firstSample, endSample) of the pixels [x0, x1) x [y0, y1) of one block
// (at most 4x4), the camera rays of each sample index traced as one packet, a lane
// joining from its pixel's first missing sample on. Every pixel gets its samples in
// the same order as one ray at a time, so the same film.
void renderBlockPackets(const TileContext& c, const CameraRays& camera, int x0, int y0, int x1, int y1,
                        int firstSample, int endSample) {
    int laneStart[kPacketSize];
    int from = endSample;
    for (int lane = 0; lane < kPacketSize; ++lane) {
        const int x = x0 + lane % kBlockSide, y = y0 + lane / kBlockSide;
        laneStart[lane] = x < x1 && y < y1 ? c.firstSampleOf(x, y, firstSample) : endSample;
        from = std::min(from, laneStart[lane]);
    }
    if (from >= endSample) return;
    const PacketMask edges = c.edges.active() ? c.edges.edgePixels(x0, y0, x1, y1) : 0;
    for (int s = from; s < endSample; ++s) {
        PacketMask active = 0;
        for (int lane = 0; lane < kPacketSize; ++lane)
            if (laneStart[lane] <= s) active |= 1u << lane;
        std::optional<PixelSample> samples[kPacketSize];
        RayPacket rays;
        for (int lane = 0; lane < kPacketSize; ++lane) {
            if (!(active >> lane & 1u)) continue;
            samples[lane].emplace(camera, c.settings, x0 + lane % kBlockSide, y0 + lane / kBlockSide, c.film.width(),
                                  s);
            rays.set(lane, samples[lane]->ray);
        }
        HitPacket hits;
        const PacketMask found = c.accel.intersectPacket(rays, active, hits);
        for (int lane = 0; lane < kPacketSize; ++lane) {
            if (!(active >> lane & 1u)) continue;
            ++c.counters.path.rays;  // the camera ray, traced here
            TracedHit first;
            first.found = found >> lane & 1u;
            if (first.found) first.hit = hits.hit(lane);
            c.addSample(x0 + lane % kBlockSide, y0 + lane / kBlockSide, *samples[lane], &first, edges >> lane & 1u);
        }
    }
}

}  // namespace

Tiling::Tiling(int width, int height, int tileSize)
    : size(std::max(1, tileSize)), columns((width + size - 1) / size), rows((height + size - 1) / size) {}

void renderTile(const Tiling& tiling, int tile, int firstSample, int endSample, const CameraRays& camera,
                const SceneView& view, const Integrator& integrator, const RenderSettings& settings, Film& film,
                int filmRow0, WorkerCounters& counters) {
    Spectrum bounces[kMaxBounceImages];
    const int bounceSlots = settings.bounceFilms ? int(settings.bounceFilms->size()) : 0;
    if (bounceSlots) {
        counters.path.bounceRadiance = bounces;
        counters.path.bounceSlots = bounceSlots;
    }
    const EdgeSampler edges(camera, view, settings, integrator);
    const TileContext context{integrator, view.accel, edges, settings, film, filmRow0, counters, bounces, bounceSlots};
    const int x0 = (tile % tiling.columns) * tiling.size;
    const int y0 = (tile / tiling.columns) * tiling.size;
    const int x1 = std::min(x0 + tiling.size, film.width());
    const int y1 = std::min(y0 + tiling.size, filmRow0 + film.height());
    if (settings.cameraPackets && integrator.usesTracedHits()) {
        for (int by = y0; by < y1; by += kBlockSide) {
            for (int bx = x0; bx < x1; bx += kBlockSide) {
                renderBlockPackets(context, camera, bx, by, std::min(bx + kBlockSide, x1), std::min(by + kBlockSide, y1),
                                   firstSample, endSample);
            }
        }
    } else {
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                const int from = context.firstSampleOf(x, y, firstSample);
                const bool edge = from < endSample && edges.active() && edges.edgePixels(x, y, x + 1, y + 1);
                for (int s = from; s < endSample; ++s) {
                    PixelSample sample(camera, settings, x, y, film.width(), s);
                    context.addSample(x, y, sample, nullptr, edge);
                }
            }
        }
    }
    counters.path.bounceRadiance = nullptr;
    counters.path.bounceSlots = 0;
}

void addWorkerCounters(const std::vector<WorkerCounters>& counters, RenderStats& stats) {
    stats.threads = int(counters.size());
    for (const WorkerCounters& c : counters) {
        stats.paths += c.paths;
        stats.rays += c.path.rays;
        stats.lengthCapped += c.path.lengthCapped;
        stats.dropped += c.film.dropped;
        stats.saturated += c.film.saturated;
    }
}

}  // namespace rt
