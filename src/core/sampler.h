// The random numbers one sample consumes, dimension after dimension. Every
// sample's sequence is a pure function of (seed, pixel, sample index): integrators
// draw from a Sampler and never from any other source, so the image does not depend
// on threads or tile order. next2D draws a pair meant to be stratified together
// (a pixel position, a point on a light, a BSDF direction).
#pragma once
#include "core/math.h"
#include "core/rng.h"

namespace rt {

class Sampler {
public:
    Sampler(uint64_t seed, uint64_t pixel, uint64_t sample) : rng_(seed, pixel, sample) {}

    float next1D() { return rng_.next1D(); }
    Vec2 next2D() {
        const float a = rng_.next1D();
        return Vec2(a, rng_.next1D());
    }

private:
    Rng rng_;
};

}  // namespace rt
