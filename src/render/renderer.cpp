#include "render/renderer.h"

#include <algorithm>
#include <vector>

#include "platform/signals.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "render/camera.h"
#include "render/tile_render.h"

namespace rt {

RenderStats render(const SceneView& view, const Integrator& integrator, const RenderSettings& settings,
                   Film& film, const ProgressFn& progress) {
    const CameraRays camera(view.scene.camera);
    const Tiling tiling(film.width(), film.height(), settings.tileSize);
    std::vector<WorkerCounters> counters(platform::threadCount());

    const bool timed = settings.timeSeconds > 0.0;
    const int target = timed ? 0 : settings.spp;
    const int first = settings.firstSample;
    int done = first;
    // A resumed film of a render stopped within a pass already holds some of it.
    int partialEnd = int(*std::max_element(film.rawCounts().begin(), film.rawCounts().end()));
    platform::Timer timer;
    // A stop signal or the end of the time budget is obeyed at the next tile, not at
    // the end of the pass (minutes for a big image): the tiles rendered so far in the
    // pass keep its samples, so their pixels hold one pass more (RenderStats::partialEnd).
    auto stopNow = [&] {
        return (settings.stopsOnSignal && platform::stopRequested()) ||
               (timed && timer.seconds() >= settings.timeSeconds);
    };
    // Passes grow 1, 2, 4, ... samples (at most 16) so progress is seen early and a
    // checkpoint comes often; with a time budget every pass is one sample.
    int passSize = 1;
    while (timed ? timer.seconds() < settings.timeSeconds : done < target) {
        const int end = timed ? done + 1 : std::min(target, done + passSize);
        uint64_t rendered = 0;
        for (const WorkerCounters& c : counters) rendered -= c.tiles;
        platform::parallelFor(tiling.count(), [&](int tile, int worker) {
            if (stopNow()) return;
            renderTile(tiling, tile, done, end, camera, view, integrator, settings, film, 0, counters[worker]);
            ++counters[worker].tiles;
        });
        for (const WorkerCounters& c : counters) rendered += c.tiles;
        if (rendered < uint64_t(tiling.count())) {
            if (rendered > 0) partialEnd = std::max(partialEnd, end);
            break;
        }
        done = end;
        passSize = std::min(passSize * 2, 16);
        if (progress) progress(done, timed ? 0 : target, timer.seconds());
        if (settings.stopsOnSignal && platform::stopRequested()) break;
    }

    RenderStats stats;
    stats.width = film.width();
    stats.height = film.height();
    const auto [fewest, most] = std::minmax_element(film.rawCounts().begin(), film.rawCounts().end());
    stats.spp = int(*fewest);
    stats.partialSpp = *most > *fewest ? int(*most) : 0;
    stats.firstSample = first;
    stats.endSample = done;
    stats.partialEnd = partialEnd > done ? partialEnd : 0;
    stats.seconds = timer.seconds();
    stats.stopped = settings.stopsOnSignal && platform::stopRequested();
    addWorkerCounters(counters, stats);
    return stats;
}

}  // namespace rt
