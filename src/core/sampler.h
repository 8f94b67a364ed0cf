// The random numbers one sample consumes, dimension after dimension. Every
// sample's sequence is a pure function of (seed, pixel, sample index): integrators
// draw from a Sampler and never from any other source, so the image does not depend
// on threads or tile order. next2D draws a pair meant to be stratified together
// (a pixel position, a point on a light, a BSDF direction).
//
// Two kinds, chosen at construction (render --sampler):
//   Independent - PCG32 numbers, each draw independent of every other;
//   Sobol       - Owen-scrambled Sobol (0,2)-sequences per draw (core/sobol.h): the
//                 samples of a pixel stratify every pair at every power of two.
#pragma once
#include <iterator>
#include <new>
#include <string>

#include "core/math.h"
#include "core/rng.h"
#include "core/sobol.h"

namespace rt {

enum class SamplerKind { Independent, Sobol };

// The --sampler names, in enum order.
constexpr const char* kSamplerNames[] = {"independent", "sobol"};
static_assert(std::size(kSamplerNames) == size_t(SamplerKind::Sobol) + 1, "one name per SamplerKind");

inline const char* samplerName(SamplerKind kind) { return kSamplerNames[int(kind)]; }

// False, leaving out untouched, when name is not one of kSamplerNames.
inline bool parseSamplerKind(const std::string& name, SamplerKind& out) {
    for (int k = 0; k < int(std::size(kSamplerNames)); ++k) {
        if (name == kSamplerNames[k]) {
            out = SamplerKind(k);
            return true;
        }
    }
    return false;
}

class Sampler {
public:
    // Only the chosen stream is set up (a few hashes, once per sample).
    Sampler(SamplerKind kind, uint64_t seed, uint64_t pixel, uint64_t sample) : kind_(kind) {
        if (kind == SamplerKind::Sobol) new (&sobol_) SobolStream(seed, pixel, sample);
        else new (&rng_) Rng(seed, pixel, sample);
    }

    float next1D() { return kind_ == SamplerKind::Sobol ? sobol_.next1D() : rng_.next1D(); }
    Vec2 next2D() {
        if (kind_ == SamplerKind::Sobol) return sobol_.next2D();
        const float a = rng_.next1D();
        return Vec2(a, rng_.next1D());
    }

    // Step past a draw whose value would go unused, at a fraction of its cost; the draws
    // after it, and so the image, are the same as if it had been made.
    void skip1D() {
        if (kind_ == SamplerKind::Sobol) sobol_.skip();
        else rng_.skip();
    }
    void skip2D() {
        if (kind_ == SamplerKind::Sobol) {
            sobol_.skip();
        } else {
            rng_.skip();
            rng_.skip();
        }
    }

private:
    SamplerKind kind_;
    union {  // kind_ says which; both are trivially copyable and destructible
        Rng rng_;
        SobolStream sobol_;
    };
};

}  // namespace rt
