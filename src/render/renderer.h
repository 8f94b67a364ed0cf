// The render loop: the image cut into tiles, tiles handed to the platform's
// workers (dynamic schedule), progressive passes of samples until the sample count
// or the time budget is reached.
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
    int spp = 64;              // samples per pixel (ignored when timeSeconds > 0)
    double timeSeconds = 0.0;  // > 0: passes of one sample until the time is spent
    int tileSize = 16;
    uint64_t seed = 0;
    // Optional: film k receives the light of paths with k bounces, the last one all
    // longer paths too, so the films sum to the image (successive approximations,
    // lecture sec. 4). At most kMaxBounceImages films, each of the image's size.
    std::vector<Film>* bounceFilms = nullptr;
};

struct RenderStats {
    int width = 0, height = 0;
    int spp = 0;
    double seconds = 0.0;
    uint64_t paths = 0;
    uint64_t rays = 0;
    uint64_t dropped = 0;
    uint64_t saturated = 0;
    uint64_t lengthCapped = 0;
    int threads = 0;
    bool stopped = false;  // a stop signal ended the render early
};

// Called after every pass with the samples done so far and the elapsed seconds.
using ProgressFn = std::function<void(int sppDone, int sppTotal, double seconds)>;

// Renders samples [film's current count, ...) into film. The camera comes from the
// scene; the image is a pure function of (scene, integrator, seed, spp), whatever the
// thread count or tile size.
RenderStats render(const SceneView& view, const Integrator& integrator, const RenderSettings& settings,
                   Film& film, const ProgressFn& progress);

}  // namespace rt
