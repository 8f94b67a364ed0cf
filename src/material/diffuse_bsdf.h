// The Bsdf of material/bsdf.h for a material with only a diffuse lobe (ks = km = 0),
// written out for the path-tracing kernels of all-diffuse scenes (integrator/kernel.h):
// no Phong axis, no lobe choice, no specular branch, and inline. Every result is bit
// for bit what Bsdf returns for such a material (tests/features_test.cpp renders the
// built-in scenes with both): same operations in the same order, with the terms of the
// absent lobes (exact zeros and a lobe probability of exactly 1) left out.
#pragma once
#include "core/warp.h"
#include "material/bsdf.h"

namespace rt {

class DiffuseBsdf {
public:
    DiffuseBsdf(const Material& material, const Vec3& geometricNormal, const Vec3& shadingNormal, const Vec3& wo)
        : kd_(material.kd), side_(geometricNormal, shadingNormal, wo) {
        // Bsdf's lobe weight; the Phong and specular weights are zero, so the total is
        // this weight and the diffuse lobe's probability exactly 1.
        const float rho = maxOf(0.0f, maxComponent(kd_));
        weight_ = std::fabs(side_.cosGeometric) > kEpsCosine ? rho : 0.0f;
        continuation_ = minOf(1.0f, rho);
    }

    Spectrum eval(const Vec3& wi, float* pdfW = nullptr) const {
        float pdf = 0.0f;
        Spectrum value(0.0f);
        if (weight_ > 0.0f && glm::dot(wi, side_.geometricNormal) > kEpsCosine) {
            const float cosShading = glm::dot(wi, side_.frame.n);
            if (cosShading > 0.0f) {
                value = kd_ * kInvPi * std::fabs(cosShading);
                pdf = cosineHemispherePdfW(cosShading);
            }
        }
        if (pdfW) *pdfW = pdf;
        return value;
    }

    bool sample(float /*uLobe: one lobe, nothing to choose*/, Vec2 u, BsdfSample& out) const {
        if (isBlack()) return false;
        const Vec3 wi = side_.frame.toWorld(sampleCosineHemisphere(u));
        float pdfW;
        const Spectrum value = eval(wi, &pdfW);
        if (!(pdfW > 0.0f)) return false;
        out.wi = wi;
        out.pdfW = pdfW;
        out.weight = value / pdfW;
        out.delta = false;
        return true;
    }

    bool hasNonDelta() const { return weight_ > 0.0f; }
    bool isBlack() const { return weight_ <= 0.0f; }
    float continuationProbability() const { return continuation_; }

private:
    Spectrum kd_;
    SurfaceSide side_;
    float weight_;
    float continuation_;
};

}  // namespace rt
