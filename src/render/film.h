// The film: per pixel and channel, the sum of sample radiances in unsigned fixed
// point, plus the sample count. Integer addition is associative, so the image is
// the same bit for bit whatever the thread count, tile order, or split of samples
// over passes, processes or resumed runs.
//
// Format: 64-bit unsigned, kFracBits = 24 fractional bits. One sample is rounded to a
// multiple of 2^-24 ~ 6.0e-8 (in the scene's radiance units) by unbiased dithered
// rounding: up with probability equal to the fraction cut off, the dither a hash of the
// sample's key, so the expected value is the sample itself (a scene of radiance 1e-9
// is not rounded to black) and the bits still depend on (seed, pixel, sample) only.
// One sample, and a pixel's sum of samples, saturate at 2^39 ~ 5.5e11. Saturation
// clamps, never wraps, and is counted.
#pragma once
#include <cstdint>
#include <vector>

#include "core/math.h"

namespace rt {

// What became of one sample on its way into the film.
struct FilmCounters {
    uint64_t dropped = 0;    // NaN, Inf or negative samples, left out of the film
    uint64_t saturated = 0;  // samples (or sums) clamped at the top of the range
};

class Film {
public:
    static constexpr int kFracBits = 24;
    static constexpr double kScale = double(1ull << kFracBits);
    static constexpr double kMaxSample = double(1ull << 39);
    static constexpr size_t kBytesPerPixel = 3 * sizeof(uint64_t) + sizeof(uint32_t);

    Film(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }

    // Adds one sample of radiance L to pixel (x, y). sampleKey identifies the sample
    // (hashKey(seed, pixel, sample index)): its dither comes from it. Only one worker
    // writes a pixel at a time (tiles own their pixels), so no atomics.
    void addSample(int x, int y, const Spectrum& L, uint64_t sampleKey, FilmCounters& counters);

    // Fixed-point value of one (clamped, non-negative) sample channel v: floor(v 2^24),
    // plus 1 when dither < the fraction cut off. dither is uniform in [0, 1).
    static uint64_t quantize(double v, double dither);
    // The dither of the sample with key sampleKey, uniform in [0, 1) (53 bits).
    static double ditherOf(uint64_t sampleKey);

    uint32_t sampleCount(int x, int y) const { return count_[index(x, y)]; }
    const uint64_t* sums(int x, int y) const { return &sum_[3 * index(x, y)]; }

    // Mean radiance per pixel as float RGB, row 0 = top.
    std::vector<float> resolve() const;

    // Adds another film of the same size, pixel by pixel (saturating): the films of
    // disjoint sample ranges merge into exactly the film of their union.
    void merge(const Film& other);

    // The raw fixed-point state, for film files: 3 sums per pixel, then the counts.
    std::vector<uint64_t>& rawSums() { return sum_; }
    std::vector<uint32_t>& rawCounts() { return count_; }
    const std::vector<uint64_t>& rawSums() const { return sum_; }
    const std::vector<uint32_t>& rawCounts() const { return count_; }
    // The memory the film holds.
    size_t bytes() const { return sum_.capacity() * sizeof(uint64_t) + count_.capacity() * sizeof(uint32_t); }

private:
    size_t index(int x, int y) const { return size_t(y) * width_ + x; }
    static uint64_t saturatingAdd(uint64_t a, uint64_t b, bool& saturated);

    int width_, height_;
    std::vector<uint64_t> sum_;
    std::vector<uint32_t> count_;
};

}  // namespace rt
