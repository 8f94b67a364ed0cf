#include "render/film.h"

#include <cmath>

#include "core/rng.h"

namespace rt {

Film::Film(int width, int height)
    : width_(width), height_(height), sum_(size_t(width) * height * 3, 0), count_(size_t(width) * height, 0) {}

double Film::ditherOf(uint64_t sampleKey) {
    // Its own stream: the sample's random numbers use hashKey(...) directly (core/rng.h).
    return double(mix64(sampleKey ^ 0xd1b54a32d192ed03ull) >> 11) * 0x1p-53;
}

uint64_t Film::quantize(double v, double dither) {
    // v 2^24 is exact in double (v is a float), and so are its floor and fraction;
    // floor(v 2^24 + dither) would round the sum first (a bias of up to its ulp).
    const double scaled = v * kScale, whole = std::floor(scaled);
    return uint64_t(whole) + (dither < scaled - whole ? 1u : 0u);
}

void Film::addSample(int x, int y, const Spectrum& L, uint64_t sampleKey, FilmCounters& counters) {
    // A non-finite or negative sample is a bug somewhere upstream; it must never
    // reach the film, and the count tells that it happened.
    if (!isFinite(L) || L.x < 0.0f || L.y < 0.0f || L.z < 0.0f) {
        ++counters.dropped;
        ++count_[index(x, y)];
        return;
    }
    uint64_t* s = &sum_[3 * index(x, y)];
    bool saturated = false;
    // One dither for the three channels: each channel's rounding is unbiased on its own.
    const double dither = ditherOf(sampleKey);
    for (int c = 0; c < 3; ++c) {
        double v = double(L[c]);
        if (v > kMaxSample) {
            v = kMaxSample;
            saturated = true;
        }
        s[c] = saturatingAdd(s[c], quantize(v, dither), saturated);
    }
    if (saturated) ++counters.saturated;
    ++count_[index(x, y)];
}

uint64_t Film::saturatingAdd(uint64_t a, uint64_t b, bool& saturated) {
    constexpr uint64_t kTop = uint64_t(1) << 63;
    const uint64_t total = a + b;
    if (total < a || total > kTop) {
        saturated = true;
        return kTop;
    }
    return total;
}

void Film::merge(const Film& other) {
    bool saturated = false;
    for (size_t i = 0; i < sum_.size(); ++i) sum_[i] = saturatingAdd(sum_[i], other.sum_[i], saturated);
    for (size_t i = 0; i < count_.size(); ++i) count_[i] += other.count_[i];
}

std::vector<float> Film::resolve() const {
    std::vector<float> rgb(sum_.size());
    for (size_t i = 0; i < count_.size(); ++i) {
        const double inv = count_[i] ? 1.0 / (double(count_[i]) * kScale) : 0.0;
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = float(double(sum_[3 * i + c]) * inv);
    }
    return rgb;
}

}  // namespace rt
