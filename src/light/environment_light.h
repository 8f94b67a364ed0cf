// Sampling directions toward an environment map (scene/environment.h).
//
// Importance: a piecewise-constant 2D distribution over the texels (rows by their sums,
// then a column within the row, as pbrt's image infinite light), each texel weighted by
// its luminance times its solid angle (2 pi / W)(cos theta0 - cos theta1), and the
// direction uniform in solid angle within the texel. pbrt weights by sin theta at the
// texel centre and samples uniformly in (u, v), for a density pdf(u,v) / (2 pi^2 sin theta);
// the exact solid angle instead gives each texel a constant density pmf / solid angle,
// so radiance / density is constant per texel and nothing divides by sin theta at the
// poles. Every texel of non-zero radiance has a non-zero density.
// Uniform: directions uniform on the sphere (the baseline the importance sampling is
// measured against, --environment-sampling uniform).
#pragma once
#include <vector>

#include "core/distribution.h"
#include "core/math.h"
#include "scene/environment.h"

namespace rt {

enum class EnvironmentSampling { Importance, Uniform };

// "importance" or "uniform".
const char* environmentSamplingName(EnvironmentSampling sampling);

class EnvironmentLight {
public:
    EnvironmentLight() = default;
    EnvironmentLight(const EnvironmentMap& map, EnvironmentSampling sampling);

    // A direction (unit, world), its radiance and solid-angle density; false where the
    // sample has no radiance.
    bool sample(Vec2 u, Vec3& wi, Spectrum& radiance, float& pdfW) const;
    // The density with which sample() produces direction wi.
    float pdfW(const Vec3& wi) const;
    // Mean radiance over the sphere, (1 / 4 pi) integral of L, the average over RGB.
    double meanRadiance() const { return meanRadiance_; }
    // Bytes of the distribution (0 under uniform sampling).
    size_t bytes() const;

private:
    const EnvironmentMap* map_ = nullptr;
    EnvironmentSampling sampling_ = EnvironmentSampling::Importance;
    Distribution1D rows_;                 // a row, by its texels' weight
    std::vector<Distribution1D> columns_; // a texel within each row
    std::vector<float> pdfW_;             // each texel's solid-angle density, row-major
    double meanRadiance_ = 0.0;
};

}  // namespace rt
