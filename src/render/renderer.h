// The render loop over a whole film: the image cut into tiles, tiles handed to the
// platform's workers (dynamic schedule), progressive passes of samples until the
// sample count or the time budget is reached. (streamed_render.h renders bands of
// rows instead, for images whose film need not be held whole.)
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "integrator/integrator.h"
#include "render/film.h"

namespace rt {

// Most per-bounce images one render can split its samples into (--bounces K: K+1).
constexpr int kMaxBounceImages = 64;

struct RenderSettings {
    int firstSample = 0;       // samples [firstSample, spp) are rendered (shards, resume)
    int spp = 64;              // end of the sample range (ignored when timeSeconds > 0)
    double timeSeconds = 0.0;  // > 0: passes of one sample until the time is spent
    int tileSize = 16;
    uint64_t seed = 0;
    SamplerKind sampler = SamplerKind::Sobol;  // render --sampler; the default by measurement (bench/README.md)
    // Camera rays per sample for the emission seen directly at the pixels on an emitter's
    // edge (render/edge_samples.h; render --edge-samples); 1: the path's own ray only, the
    // lecture's estimator. 16 by measurement (bench/README.md, "Edge samples").
    int edgeSamples = 16;
    // Optional: film k receives the light of paths with k bounces, the last one all
    // longer paths too, so the films sum to the image (successive approximations,
    // lecture sec. 4). At most kMaxBounceImages films, each of the image's size.
    std::vector<Film>* bounceFilms = nullptr;
    // Camera rays of each 4x4 pixel block traced as one packet (Accel::intersectPacket)
    // and their hits handed to Integrator::LiTraced, for the methods that take them.
    // false: one camera ray at a time, traced by Li (the reference; same image).
    bool cameraPackets = true;
    // false: a stop signal does not end the render (render-mpi, whose ranks agree on
    // when to stop, after a pass).
    bool stopsOnSignal = true;
};

struct RenderStats {
    int width = 0, height = 0;
    int spp = 0;                       // samples per pixel now in the film (the fewest)
    int partialSpp = 0;                // > spp: what the pixels of a pass cut short hold
    int firstSample = 0, endSample = 0; // the range every pixel got from this call
    int partialEnd = 0;                // > endSample: a stop within a pass gave some
                                       // tiles the samples [endSample, partialEnd) too
    double seconds = 0.0;
    uint64_t paths = 0;
    uint64_t rays = 0;
    uint64_t dropped = 0;
    uint64_t saturated = 0;
    uint64_t lengthCapped = 0;
    int threads = 0;
    bool stopped = false;  // a stop signal ended the render early
    bool streamed = false; // rendered in bands of rows (streamed_render.h), not into a whole film
    size_t bandBytes = 0;  // streamed: the films of the bands in flight
};

// Called after every pass with the samples done so far and the elapsed seconds.
using ProgressFn = std::function<void(int sppDone, int sppTotal, double seconds)>;

// Adds samples [firstSample, spp) of every pixel to film (with a time budget: from
// firstSample on, one sample per pass, until the time is spent). The camera comes from
// the scene; the film is a pure function of (scene, integrator, seed, sample range),
// whatever the thread count or tile size. A stop signal or the end of the budget ends
// the render at the next tile: the pass under way is left with some tiles done
// (partialEnd). A pixel that holds more than firstSample samples (the film of a render
// so stopped, resumed) continues from its own count: the film then holds samples
// [0, n) of every pixel, n its count, exactly what an uninterrupted render gives.
RenderStats render(const SceneView& view, const Integrator& integrator, const RenderSettings& settings,
                   Film& film, const ProgressFn& progress);

}  // namespace rt
