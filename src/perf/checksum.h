// Checksums of a benchmark's exact results, which must be the same on every machine
// and thread count (see bench/README.md, "Benchmark mode", for the build options
// that can change them). Every value is hashed as little-endian bytes, so the
// checksums do not depend on the host's byte order.
#pragma once
#include <cstdint>

#include "perf/ray_workload.h"
#include "render/film.h"

namespace rt::perf {

// 64-bit FNV-1a (Fowler, Noll, Vo).
class Fnv1a64 {
public:
    void add(uint64_t value, int bytes) {
        for (int i = 0; i < bytes; ++i) {
            state_ ^= (value >> (8 * i)) & 0xffu;
            state_ *= 0x100000001b3ull;  // the 64-bit FNV prime
        }
    }
    // n zero bytes: each multiplies the state by the prime (x ^ 0 = x), so all of them
    // multiply it by prime^n, by squaring: the same value in O(log n).
    void addZeros(uint64_t n) {
        for (uint64_t factor = 0x100000001b3ull; n; n >>= 1, factor *= factor)
            if (n & 1) state_ *= factor;
    }
    uint64_t value() const { return state_; }

private:
    uint64_t state_ = 0xcbf29ce484222325ull;  // the 64-bit FNV offset basis
};

// The width, the height and then, pixel by pixel in row order, the three fixed-point
// sums and the sample count: the film's whole integer contents.
uint64_t filmChecksum(const Film& film);

// The same checksum of an image's film taken band by band, top band first (a streamed
// render's bands: render/streamed_render.h).
class FilmChecksum {
public:
    FilmChecksum(int width, int height);
    void addRows(const Film& band);  // the band's rows, which follow those added before
    void addEmptyRows(int rows);     // rows of pixels with no samples (all zeros)
    uint64_t value() const { return hash_.value(); }

private:
    Fnv1a64 hash_;
    int width_;
};

// The bits of t of every ray the set uses (closest hit, or 1/0 for occlusion). Not
// the primitive ids: a tie on a shared edge may go either way.
uint64_t answersChecksum(const RaySet& set, const RayAnswers& answers);

}  // namespace rt::perf
