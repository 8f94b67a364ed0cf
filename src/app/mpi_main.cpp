// render-mpi: the `render` command with its samples shared among MPI ranks,
//   mpirun -np N render-mpi SCENE [options]
// Every rank loads the scene and renders its part of each pass on its own threads;
// the films are reduced to rank 0 by integer sums, and rank 0 writes the outputs and
// the summary. The film holds the same bits as one process rendering the same samples.
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iterator>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/options.h"
#include "platform/signals.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "scene/input_error.h"

namespace rt {
namespace {

int worldRank = 0, worldSize = 1;

// Every rank loads and checks the same input, so all fail alike, or one alone (a file
// missing on its machine). Before rendering they agree: on any failure all exit with
// the worst status (2, bad input, first), and only the lowest rank with it prints,
// so the user sees one line as from `render`.
struct Verdict {
    int status, rank;  // the layout of MPI_2INT, for MPI_MAXLOC
};
bool agreed = false;  // after this, a failing rank can only abort the job

Verdict agree(int status) {
    const Verdict mine{status, worldRank};
    Verdict all{};
    MPI_Allreduce(&mine, &all, 1, MPI_2INT, MPI_MAXLOC, MPI_COMM_WORLD);
    agreed = true;
    return all;
}

struct OtherRankFailed {
    int status;
};

// The counters of RenderStats that add up over passes and ranks.
constexpr uint64_t RenderStats::*kCounters[] = {&RenderStats::paths, &RenderStats::rays, &RenderStats::dropped,
                                                &RenderStats::saturated, &RenderStats::lengthCapped};

// Film sums saturate at 2^63 (film.h), and two of them can add past 2^64, so the
// reduction saturates as Film::merge does. With no term negative, the clamped sum
// is the same in any order: the bits of one process.
void saturatingSum(void* in, void* inout, int* length, MPI_Datatype*) {
    constexpr uint64_t kTop = uint64_t(1) << 63;
    const auto* a = static_cast<const uint64_t*>(in);
    auto* b = static_cast<uint64_t*>(inout);
    for (int i = 0; i < *length; ++i) {
        const uint64_t total = a[i] + b[i];
        b[i] = total < a[i] || total > kTop ? kTop : total;
    }
}

// Sums data over the ranks into rank 0's, in pieces: MPI counts are ints, and the
// library's scratch memory grows with the piece.
template <typename T>
void reduceToRoot(std::vector<T>& data, MPI_Datatype type, MPI_Op op) {
    constexpr size_t kPiece = size_t(1) << 24;
    for (size_t at = 0; at < data.size(); at += kPiece) {
        T* piece = data.data() + at;
        const int n = int(std::min(kPiece, data.size() - at));
        MPI_Reduce(worldRank == 0 ? MPI_IN_PLACE : piece, piece, n, type, op, 0, MPI_COMM_WORLD);
    }
}

void reduceFilm(Film& film, MPI_Op saturating) {
    reduceToRoot(film.rawSums(), MPI_UINT64_T, saturating);
    reduceToRoot(film.rawCounts(), MPI_UINT32_T, MPI_SUM);
}

// Samples [firstSample, spp) of part, all of them whatever signal comes (a rank must
// not leave a gap in the film's sample range).
void renderPart(const SceneView& view, const Integrator& integrator, RenderSettings part, Film& film,
                RenderStats& total) {
    part.stopsOnSignal = false;
    const RenderStats stats = render(view, integrator, part, film, nullptr);
    for (const auto counter : kCounters) total.*counter += stats.*counter;
}

// Pass after pass, the samples [s, e) of a pass are split over the ranks as --shard
// K/N splits a render: rank r renders [s + r(e-s)/N, s + (r+1)(e-s)/N). After every
// pass the ranks agree whether to go on, so a stop signal on any rank, or with --time
// rank 0's clock, ends them all after the same pass: the film then holds the samples
// [first, e), the bits of one process rendering them, and its checkpoint is exact.
// Passes grow to 16 samples per rank like render()'s; with --time they are one.
RenderStats renderShared(const SceneView& view, const Integrator& integrator, const RenderSettings& settings,
                         Film& film, const ProgressFn& progress) {
    if (const Verdict v = agree(0); v.status) throw OtherRankFailed{v.status};
    enum : int { kStopped = 1, kTimeUp = 2 };
    const bool timed = settings.timeSeconds > 0.0;
    platform::Timer timer;
    RenderStats total;
    int done = settings.firstSample, perRank = 1, flags = 0;
    // Rank 0's film may hold the samples of a resumed render, the others start empty.
    // A checkpoint of `render` stopped within a pass has some pixels ahead: rank 0
    // completes that pass first, so that the ranks share passes from one sample on.
    const int ahead = int(*std::max_element(film.rawCounts().begin(), film.rawCounts().end()));
    if (worldRank != 0) film = Film(film.width(), film.height());
    if (ahead > done) {
        RenderSettings completion = settings;
        completion.timeSeconds = 0.0;
        completion.spp = ahead;
        if (worldRank == 0) renderPart(view, integrator, completion, film, total);
        done = ahead;
    }
    for (bool more = timed || done < settings.spp; more;) {
        const int end = timed ? done + worldSize : std::min(settings.spp, done + perRank * worldSize);
        RenderSettings part = settings;
        part.timeSeconds = 0.0;
        part.firstSample = done + int(int64_t(worldRank) * (end - done) / worldSize);
        part.spp = done + int(int64_t(worldRank + 1) * (end - done) / worldSize);
        renderPart(view, integrator, part, film, total);
        done = end;
        if (!timed) perRank = std::min(2 * perRank, 16);
        flags = (platform::stopRequested() ? kStopped : 0) |
                (worldRank == 0 && timed && timer.seconds() >= settings.timeSeconds ? kTimeUp : 0);
        MPI_Allreduce(MPI_IN_PLACE, &flags, 1, MPI_INT, MPI_BOR, MPI_COMM_WORLD);
        if (worldRank == 0 && progress) progress(done, timed ? 0 : settings.spp, timer.seconds());
        more = !flags && (timed || done < settings.spp);
    }

    MPI_Op saturating;
    MPI_Op_create(&saturatingSum, /*commute=*/1, &saturating);
    reduceFilm(film, saturating);
    if (settings.bounceFilms)
        for (Film& bounceFilm : *settings.bounceFilms) reduceFilm(bounceFilm, saturating);
    MPI_Op_free(&saturating);
    uint64_t counters[std::size(kCounters)];
    for (size_t i = 0; i < std::size(kCounters); ++i) counters[i] = total.*kCounters[i];
    MPI_Reduce(worldRank == 0 ? MPI_IN_PLACE : counters, counters, int(std::size(counters)), MPI_UINT64_T, MPI_SUM,
               0, MPI_COMM_WORLD);
    for (size_t i = 0; i < std::size(kCounters); ++i) total.*kCounters[i] = counters[i];
    total.threads = platform::threadCount();  // the summary counts the threads of all ranks
    MPI_Reduce(worldRank == 0 ? MPI_IN_PLACE : &total.threads, &total.threads, 1, MPI_INT, MPI_SUM, 0,
               MPI_COMM_WORLD);

    total.width = film.width();
    total.height = film.height();
    total.spp = int(film.sampleCount(0, 0));
    total.firstSample = settings.firstSample;
    total.endSample = done;
    total.seconds = timer.seconds();
    total.stopped = flags & kStopped;
    return total;
}

int run(int argc, char** argv) {
    const Options o = parseOptions(argc, argv);
    // A checkpoint during the render would need every rank's film; the one a stop
    // signal writes comes after the reduction and is exact.
    if (o.checkpointEvery > 0.0)
        throw InputError("render-mpi has no --checkpoint-every (a stop signal still writes the checkpoint)");
    if ((o.help || o.listScenes) && worldRank != 0) return 0;
    SampleRendering rendering;
    rendering.render = renderShared;
    rendering.reports = worldRank == 0;
    rendering.streams = false;
    return renderCommand(argc, argv, rendering);
}

}  // namespace
}  // namespace rt

int main(int argc, char** argv) {
    int threading = 0;  // only the main thread calls MPI; the workers render
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &threading);
    MPI_Comm_rank(MPI_COMM_WORLD, &rt::worldRank);
    MPI_Comm_size(MPI_COMM_WORLD, &rt::worldSize);
    int status = 0;
    std::string message;
    try {
        status = rt::run(argc, argv);
    } catch (const rt::OtherRankFailed& f) {
        status = f.status;
    } catch (const rt::InputError& e) {
        status = 2;
        message = e.what();
    } catch (const std::exception& e) {
        status = 1;
        message = e.what();
    }
    if (!message.empty()) {
        if (rt::agreed) {
            std::fprintf(stderr, "render: rank %d: %s\n", rt::worldRank, message.c_str());
            MPI_Abort(MPI_COMM_WORLD, status);
        }
        const rt::Verdict v = rt::agree(status);
        if (v.rank == rt::worldRank) std::fprintf(stderr, "render: %s\n", message.c_str());
        status = v.status;
    }
    MPI_Finalize();
    return status;
}
