// Film files: the exact fixed-point state of a film, so a render can be resumed
// (checkpoints) or split over processes and machines (shards) and merged bit for bit.
//
// Layout: a text header, then little-endian binary data:
//   rt-film 1
//   size W H
//   fingerprint HEX          (scene and settings; films of other input are refused)
//   samples B0 E0 [B1 E1 ...]  (the sample index ranges [B, E) the film holds)
//   [partial B E]            (a render stopped within a pass: some pixels, not all,
//                             also hold [B, E), the others part of it or none)
//   data
//   3*W*H uint64 sums, W*H uint32 counts
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "render/film.h"

namespace rt {

struct FilmInfo {
    uint64_t fingerprint = 0;
    std::vector<std::pair<int, int>> samples;  // disjoint, sorted [begin, end) ranges
    std::pair<int, int> partial{0, 0};         // non-empty: the pass a stop cut short

    bool isPartial() const { return partial.second > partial.first; }
    // Every pixel holds samples [0, n) for its own n: a render from sample 0, stopped or
    // not, that --resume continues exactly.
    bool startsAtZero() const;
};

// "" on success, else a one-line message. Written to a temporary and renamed.
std::string writeFilmFile(const std::string& path, const Film& film, const FilmInfo& info);

// Throws InputError naming the file on any malformed or truncated content, or sample
// counts that are not what the samples (and partial) lines say.
Film readFilmFile(const std::string& path, FilmInfo& info);

// Merges b's ranges into a's; throws InputError (naming `what`) if they overlap.
void mergeSampleRanges(std::vector<std::pair<int, int>>& a, const std::vector<std::pair<int, int>>& b,
                       const std::string& what);

}  // namespace rt
