#include "render/streamed_render.h"

#include <algorithm>
#include <vector>

#include "platform/signals.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "render/tile_render.h"

namespace rt {

namespace {

// Bands are rendered a group at a time, all threads on the group's tiles, then written
// while the threads wait. A group holds at least this many pixels (28 MiB of film):
// enough that the wait for its last tile and the threads' restart cost little (groups
// of one band of 2048 pixels made a 2048 x 2048 render 20% slower on a loaded machine,
// the threads woken 128 times), few enough that the films in flight stay tens of MiB
// whatever the image (4 bands at 16384 pixels wide).
constexpr int64_t kPixelsPerGroup = int64_t(1) << 20;
// A tile's samples are rendered in pieces of this many (as the passes of render() are
// at most), so a stop signal is obeyed soon at any sample count. Each pixel gets its
// samples in the same order either way: the same film.
constexpr int kSamplesPerPiece = 16;

}  // namespace

RenderStats renderStreamed(const SceneView& view, const Integrator& integrator, const RenderSettings& settings,
                           int width, int height, const BandSink& sink, const ProgressFn& progress) {
    const CameraRays camera(view.scene.camera);
    const Tiling tiling(width, height, settings.tileSize);
    std::vector<WorkerCounters> counters(platform::threadCount());
    const int64_t bandPixels = int64_t(width) * tiling.size;
    const int groupBands = int(std::clamp<int64_t>((kPixelsPerGroup + bandPixels - 1) / bandPixels, 1, tiling.rows));
    platform::Timer timer;
    RenderStats stats;
    std::vector<Film> bands;
    for (int firstBand = 0; firstBand < tiling.rows; firstBand += groupBands) {
        const int endBand = std::min(tiling.rows, firstBand + groupBands);
        bands.clear();
        for (int b = firstBand; b < endBand; ++b)
            bands.emplace_back(width, std::min(tiling.size, height - b * tiling.size));
        const int firstTile = firstBand * tiling.columns;
        platform::parallelFor((endBand - firstBand) * tiling.columns, [&](int i, int worker) {
            const int tile = firstTile + i;
            const int band = tile / tiling.columns;
            for (int s = settings.firstSample; s < settings.spp; s += kSamplesPerPiece) {
                if (platform::stopRequested()) return;  // the rest of the band stays empty, black
                renderTile(tiling, tile, s, std::min(settings.spp, s + kSamplesPerPiece), camera, view, integrator,
                           settings, bands[band - firstBand], band * tiling.size, counters[worker]);
            }
            ++counters[worker].tiles;
        });
        size_t bytes = 0;
        bool written = true;
        for (int b = firstBand; b < endBand && written; ++b) {
            bytes += bands[b - firstBand].bytes();
            written = sink(b * tiling.size, bands[b - firstBand]);
        }
        stats.bandBytes = std::max(stats.bandBytes, bytes);
        if (!written || platform::stopRequested()) break;
        if (progress) progress(std::min(height, endBand * tiling.size), height, timer.seconds());
    }

    addWorkerCounters(counters, stats);
    uint64_t rendered = 0;
    for (const WorkerCounters& c : counters) rendered += c.tiles;
    const bool whole = rendered == uint64_t(tiling.count());
    stats.width = width;
    stats.height = height;
    stats.spp = whole ? settings.spp - settings.firstSample : 0;
    stats.partialSpp = whole || stats.paths == 0 ? 0 : settings.spp - settings.firstSample;  // at most
    stats.firstSample = settings.firstSample;
    stats.endSample = whole ? settings.spp : settings.firstSample;
    stats.partialEnd = stats.partialSpp ? settings.spp : 0;
    stats.seconds = timer.seconds();
    stats.stopped = platform::stopRequested();
    stats.streamed = true;
    return stats;
}

}  // namespace rt
