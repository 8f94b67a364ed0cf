#include "light/environment_light.h"

#include <cmath>

#include "core/trig.h"
#include "core/warp.h"

namespace rt {

namespace {

// Rec. 709 luminance.
double luminance(const Spectrum& s) { return 0.2126 * s.x + 0.7152 * s.y + 0.0722 * s.z; }

// cos theta at the top edge of row `row` of `height` rows (theta = pi row / height), in
// double without libm (core/trig.h): the same solid angles and directions everywhere.
double rowEdgeCos(int row, int height) { return cosPi(double(row) / double(height)); }

}  // namespace

const char* environmentSamplingName(EnvironmentSampling sampling) {
    return sampling == EnvironmentSampling::Importance ? "importance" : "uniform";
}

EnvironmentLight::EnvironmentLight(const EnvironmentMap& map, EnvironmentSampling sampling)
    : map_(&map), sampling_(sampling) {
    const int w = map.width(), h = map.height();
    const bool importance = sampling == EnvironmentSampling::Importance;
    std::vector<double> rowWeights(h), texelWeights(w);
    std::vector<double> texelSolidAngle(h);
    if (importance) {
        columns_.resize(h);
        pdfW_.resize(size_t(w) * h);
    }
    double radiantSum = 0.0;
    for (int y = 0; y < h; ++y) {
        const double omega = (2.0 * 3.14159265358979323846 / w) * (rowEdgeCos(y, h) - rowEdgeCos(y + 1, h));
        texelSolidAngle[y] = omega;
        double row = 0.0;
        for (int x = 0; x < w; ++x) {
            const Spectrum& L = map.texel(x, y);
            radiantSum += double(average(L)) * omega;
            texelWeights[x] = luminance(L) * omega;
            row += texelWeights[x];
        }
        rowWeights[y] = row;
        if (importance) columns_[y] = Distribution1D(texelWeights);
    }
    meanRadiance_ = radiantSum / (4.0 * 3.14159265358979323846);
    if (!importance) return;
    rows_ = Distribution1D(rowWeights);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            pdfW_[size_t(y) * w + x] = float(double(rows_.pmf(y)) * columns_[y].pmf(x) / texelSolidAngle[y]);
}

bool EnvironmentLight::sample(Vec2 u, Vec3& wi, Spectrum& radiance, float& pdfW) const {
    if (sampling_ == EnvironmentSampling::Uniform) {
        wi = sampleUniformSphere(u);
        pdfW = uniformSpherePdfW();
    } else {
        float uRow, uColumn;
        const size_t y = rows_.sample(u.y, uRow);
        const size_t x = columns_[y].sample(u.x, uColumn);
        const int w = map_->width(), h = map_->height();
        const float across = (float(x) + uColumn) / float(w);  // the map's u, 0 at the left edge
        const float cos0 = float(rowEdgeCos(int(y), h)), cos1 = float(rowEdgeCos(int(y) + 1, h));
        wi = map_->direction(across, cos0 + (cos1 - cos0) * uRow);
        // The density of the texel wi looks up, which rounding may make a neighbour's:
        // the pair (radiance, density) is always the one pdfW(wi) and a ray see.
        const size_t texel = map_->texelIndex(wi);
        pdfW = pdfW_[texel];
        radiance = map_->texel(texel);
        return pdfW > 0.0f && !isBlack(radiance);
    }
    radiance = map_->radiance(wi);
    return !isBlack(radiance);
}

float EnvironmentLight::pdfW(const Vec3& wi) const {
    if (sampling_ == EnvironmentSampling::Uniform) return uniformSpherePdfW();
    return pdfW_[map_->texelIndex(wi)];
}

size_t EnvironmentLight::bytes() const {
    size_t b = pdfW_.capacity() * sizeof(float) + rows_.size() * (sizeof(float) + sizeof(double));
    for (const Distribution1D& c : columns_) b += c.size() * (sizeof(float) + sizeof(double)) + sizeof(c);
    return b;
}

}  // namespace rt
