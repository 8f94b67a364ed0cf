#include "render/film.h"

namespace rt {

Film::Film(int width, int height)
    : width_(width), height_(height), sum_(size_t(width) * height * 3, 0), count_(size_t(width) * height, 0) {}

void Film::addSample(int x, int y, const Spectrum& L, FilmCounters& counters) {
    // A non-finite or negative sample is a bug somewhere upstream; it must never
    // reach the film, and the count tells that it happened.
    if (!isFinite(L) || L.x < 0.0f || L.y < 0.0f || L.z < 0.0f) {
        ++counters.dropped;
        ++count_[index(x, y)];
        return;
    }
    uint64_t* s = &sum_[3 * index(x, y)];
    bool saturated = false;
    for (int c = 0; c < 3; ++c) {
        double v = double(L[c]);
        if (v > kMaxSample) {
            v = kMaxSample;
            saturated = true;
        }
        s[c] = saturatingAdd(s[c], uint64_t(v * kScale + 0.5), saturated);  // rounded to nearest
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
