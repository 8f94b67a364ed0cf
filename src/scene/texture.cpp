#include "scene/texture.h"

#include <cstdint>
#include <utility>

#include "core/exp_log.h"

namespace rt {

namespace {

// floor(x) for |x| < 2^31 without libm (the render loop's rule, Makefile math-check).
int floorToInt(float x) {
    const int i = int(x);
    return float(i) > x ? i - 1 : i;
}

// x mod n in [0, n).
int wrap(int x, int n) {
    const int r = x % n;
    return r < 0 ? r + n : r;
}

int clampTo(int x, int n) { return x < 0 ? 0 : (x >= n ? n - 1 : x); }

// The source texels a texel of the half-size level averages along one axis: 2i and
// 2i + 1, and on an odd axis the last texel takes the leftover third one as well.
struct Span {
    int first, count;
};
Span sourceSpan(int i, int halfSize, int size) {
    return {2 * i, (i == halfSize - 1 && size % 2 == 1 && size > 1) ? 3 : (size > 1 ? 2 : 1)};
}

}  // namespace

Texture::Texture(std::string path, TextureUse use, int width, int height, int channels, std::vector<float> texels)
    : path_(std::move(path)), use_(use), channels_(channels) {
    levels_.push_back({width, height, std::move(texels), {}, nullptr});
    buildPyramid(width, height);
}

Texture::Texture(std::string path, TextureUse use, int width, int height, int channels, std::vector<uint8_t> codes,
                 const std::array<float, 256>& decode)
    : path_(std::move(path)), use_(use), channels_(channels) {
    levels_.push_back({width, height, {}, std::move(codes), decode.data()});
    buildPyramid(width, height);
}

// A box-filtered pyramid below level 0 down to 1 x 1, each level half the one before
// (rounded down).
void Texture::buildPyramid(int width, int height) {
    const int channels = channels_;
    while (levels_.back().width > 1 || levels_.back().height > 1) {
        const Level& fine = levels_.back();
        Level coarse;
        coarse.width = fine.width > 1 ? fine.width / 2 : 1;
        coarse.height = fine.height > 1 ? fine.height / 2 : 1;
        coarse.texels.assign(size_t(coarse.width) * coarse.height * channels, 0.0f);
        for (int y = 0; y < coarse.height; ++y) {
            const Span sy = sourceSpan(y, coarse.height, fine.height);
            for (int x = 0; x < coarse.width; ++x) {
                const Span sx = sourceSpan(x, coarse.width, fine.width);
                const float weight = 1.0f / float(sx.count * sy.count);
                float* out = &coarse.texels[(size_t(y) * coarse.width + x) * channels];
                for (int j = 0; j < sy.count; ++j)
                    for (int i = 0; i < sx.count; ++i) {
                        const size_t in = (size_t(sy.first + j) * fine.width + sx.first + i) * channels;
                        for (int c = 0; c < channels; ++c) out[c] += weight * fine.value(in + c);
                    }
            }
        }
        levels_.push_back(std::move(coarse));
    }
    texelsPerUnit_ = std::sqrt(float(width) * float(height));
}

size_t Texture::bytes() const {
    size_t sum = path_.capacity() + levels_.capacity() * sizeof(Level);
    for (const Level& l : levels_) sum += l.texels.capacity() * sizeof(float) + l.codes.capacity();
    return sum;
}

Spectrum Texture::texel(size_t level, int x, int y) const {
    const Level& l = levels_[level];
    const size_t i = (size_t(y) * l.width + x) * channels_;
    return channels_ == 3 ? Spectrum(l.value(i), l.value(i + 1), l.value(i + 2)) : Spectrum(l.value(i));
}

namespace {

// (s, t) in texels of a width x height level, t from the top; texel centres at
// half-integers. value(i) is the level's i-th number: a template, so that the choice of
// codes or floats is made once a lookup, not once a texel.
template <typename Value>
Spectrum bilinearOf(int width, int height, int channels, float s, float t, bool clamp, Value value) {
    const float sc = s - 0.5f, tc = t - 0.5f;
    const int x0 = floorToInt(sc), y0 = floorToInt(tc);
    const float fx = sc - float(x0), fy = tc - float(y0);
    const auto at = [&](int x, int y) {
        x = clamp ? clampTo(x, width) : wrap(x, width);
        y = clamp ? clampTo(y, height) : wrap(y, height);
        const size_t i = (size_t(y) * width + x) * channels;
        return channels == 3 ? Spectrum(value(i), value(i + 1), value(i + 2)) : Spectrum(value(i));
    };
    return (1.0f - fy) * ((1.0f - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
           fy * ((1.0f - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

}  // namespace

Spectrum Texture::bilinear(const Level& level, float s, float t, bool clamp) const {
    if (level.decode)
        return bilinearOf(level.width, level.height, channels_, s, t, clamp,
                          [&](size_t i) { return level.decode[level.codes[i]]; });
    return bilinearOf(level.width, level.height, channels_, s, t, clamp, [&](size_t i) { return level.texels[i]; });
}

Spectrum Texture::lookup(Vec2 uv, float width, bool clamp) const {
    // Wrap first, in uv, so that huge coordinates keep their digits for the fraction.
    float u = uv.x, v = uv.y;
    if (clamp) {
        u = minOf(1.0f, maxOf(0.0f, u));
        v = minOf(1.0f, maxOf(0.0f, v));
    } else if (u < 0.0f || u >= 1.0f || v < 0.0f || v >= 1.0f) {
        if (!(u > -0x1p30f && u < 0x1p30f && v > -0x1p30f && v < 0x1p30f)) return mean();  // or NaN
        u -= float(floorToInt(u));
        v -= float(floorToInt(v));
    }
    // v = 0 is the bottom row; row 0 of the texels is the top.
    const float t = 1.0f - v;
    const float texels = width * texelsPerUnit_;
    const float lod = texels > 1.0f ? flog(texels) * (1.0f / 0.693147181f) : 0.0f;
    const float last = float(levels_.size() - 1);
    if (!(lod < last)) return mean();
    const int l0 = int(lod);
    const float f = lod - float(l0);
    const Level& a = levels_[size_t(l0)];
    const Spectrum fine = bilinear(a, u * float(a.width), t * float(a.height), clamp);
    if (f == 0.0f) return fine;
    const Level& b = levels_[size_t(l0) + 1];
    return (1.0f - f) * fine + f * bilinear(b, u * float(b.width), t * float(b.height), clamp);
}

}  // namespace rt
