#include "app/film_plan.h"

#include <cstdint>

#include "app/outputs.h"
#include "render/film.h"
#include "scene/input_error.h"

namespace rt {

namespace {

// Auto streams a film larger than this. A whole film costs 28 bytes a pixel but lets a
// stop signal write an exact checkpoint to resume from, which a streamed render cannot:
// its finished rows are already in the image files and the rest never existed. Up to
// 256 MiB (9.6 Mpixels, more than 4K UHD) that memory is cheap on the machines we aim
// at, down to a board with 1 GiB, so such renders keep it; beyond, the film soon
// outgrows the machine (7 GiB at 16384 x 16384) and streaming keeps the render within
// tens of MiB. Asking for a checkpoint (--checkpoint) keeps the whole film at any size.
constexpr uint64_t kStreamAboveBytes = uint64_t(256) << 20;

// What needs the whole film, or "".
std::string wholeFilmNeed(const Options& o, const std::vector<std::string>& outputs, bool bounceImages, bool mpi) {
    if (o.timeSeconds > 0.0) return "--time renders passes over the whole film";
    if (!o.resumePath.empty()) return "--resume continues a whole film";
    if (o.shardCount) return "--shard writes a film to merge";
    if (!o.checkpointPath.empty() || o.checkpointEvery > 0.0) return "a checkpoint is the whole film";
    if (bounceImages) return "--bounces keeps a film per bounce";
    for (const std::string& path : outputs)
        if (isFilmPath(path)) return path + " is the whole film";
    if (mpi) return "render-mpi sums the whole films of its ranks";
    return "";
}

std::string mebibytes(uint64_t bytes) { return std::to_string((bytes + (1u << 19)) >> 20) + " MiB"; }

}  // namespace

FilmPlan planFilm(const Options& o, const std::vector<std::string>& outputs, bool bounceImages, bool mpi, int width,
                  int height) {
    const std::string need = wholeFilmNeed(o, outputs, bounceImages, mpi);
    if (!need.empty() && o.stream == StreamChoice::On) throw InputError("--stream on: " + need);
    if (!need.empty()) return {false, need};
    if (o.stream == StreamChoice::On) return {true, "--stream on"};
    if (o.stream == StreamChoice::Off) return {false, "--stream off"};
    const uint64_t bytes = uint64_t(width) * uint64_t(height) * Film::kBytesPerPixel;
    if (bytes > kStreamAboveBytes)
        return {true, "the whole film would take " + mebibytes(bytes) + ", more than " + mebibytes(kStreamAboveBytes)};
    return {false, "the whole film takes " + mebibytes(bytes) + ", at most " + mebibytes(kStreamAboveBytes) +
                       ": kept, so a stop writes a checkpoint"};
}

}  // namespace rt
