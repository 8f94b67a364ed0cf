// One tile's samples into a film: what the whole-film passes (renderer.cpp) and the
// streamed bands of rows (streamed_render.cpp) share.
#pragma once
#include <cstdint>
#include <vector>

#include "render/camera.h"
#include "render/renderer.h"

namespace rt {

// The image cut into square tiles, numbered row by row from the top left.
struct Tiling {
    int size, columns, rows;
    Tiling(int width, int height, int tileSize);
    int count() const { return columns * rows; }
};

// Per-worker counters on their own cache line, summed once after the render.
struct alignas(64) WorkerCounters {
    PathCounters path;
    FilmCounters film;
    uint64_t paths = 0;  // samples rendered
    uint64_t tiles = 0;  // tiles given all their samples (of the pass)
};

// Adds samples [max(firstSample, n), endSample) of every pixel of the tile to film,
// n being the samples the pixel already holds: a pixel that a pass cut short by a stop
// left one pass ahead continues from its own count. film covers the image's full width
// and its rows [filmRow0, filmRow0 + film.height()); per-bounce films only with
// filmRow0 = 0 and the image's height.
void renderTile(const Tiling& tiling, int tile, int firstSample, int endSample, const CameraRays& camera,
                const SceneView& view, const Integrator& integrator, const RenderSettings& settings, Film& film,
                int filmRow0, WorkerCounters& counters);

// The counters' sums into stats (paths, rays, dropped, saturated, length cap, threads).
void addWorkerCounters(const std::vector<WorkerCounters>& counters, RenderStats& stats);

}  // namespace rt
