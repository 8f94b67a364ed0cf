// The Bsdf of material/bsdf.h with the GGX microfacet lobes of scene/scene.h's model on top,
// for the path-tracing kernels of scenes with rough materials (integrator/kernel.h,
// kKernelMicrofacet); the other kernels have no microfacet code. Conventions as bsdf.h.
//
// Lobes, each chosen for sampling by an estimate of its weight, the pdf including that
// choice (one-sample MIS over the lobes, balance heuristic, as Bsdf does):
//   smooth      the material's other lobes: a Bsdf without the rough parts;
//   base        metallic-roughness: (1 - metallic) kd/pi (1 - F(wo.h)) with Schlick's F for
//               F0 = 0.04, h the half vector; cosine-sampled;
//   specular    GGX reflection F D G2 / (4 |cos_i| |cos_o|), with F = km (rough mirror) or
//               Schlick's F for F0 = mix(0.04, kd, metallic) (metallic-roughness); visible
//               normals sampled (Heitz 2018);
//   dielectric  rough glass, Walter et al. 2007 (eqs. 20, 21) times km, with the exact
//               dielectric Fresnel of the microfacet normal: visible normals sampled, then
//               reflection with probability F(wo.m), else refraction; transmitted radiance
//               scales by (eta_wo / eta_wi)^2 as the smooth glass's does (Veach 1997 sec. 5.2).
// The GGX lobes need wo above the shading plane and away from the geometric tangent plane
// (kEpsCosine); reflected wi must lie on wo's side of both planes, transmitted wi on the
// other side of both. Single scattering only: the energy that light scattered more than
// once between microfacets would carry is lost (scenes/README.md gives how much).
// A material without GGX lobes gets Bsdf's results bit for bit.
#pragma once
#include "material/bsdf.h"
#include "material/ggx.h"

namespace rt {

class MicrofacetBsdf {
public:
    MicrofacetBsdf(const Material& material, const Vec3& geometricNormal, const Vec3& shadingNormal,
                   const Vec3& wo);

    Spectrum eval(const Vec3& wi, float* pdfW = nullptr) const;
    float pdf(const Vec3& wi) const {
        float pdfW;
        eval(wi, &pdfW);
        return pdfW;
    }
    bool sample(float uLobe, Vec2 u, BsdfSample& out) const;

    bool hasNonDelta() const { return microfacet_ ? totalWeight_ > 0.0f : smooth_.hasNonDelta(); }
    bool isBlack() const { return microfacet_ ? totalWeight_ <= 0.0f : smooth_.isBlack(); }
    float continuationProbability() const { return continuation_; }
    const Frame& frame() const { return smooth_.frame(); }

private:
    enum Lobe { kSmooth, kBase, kSpecular, kDielectric, kLobeCount };

    // f |cos(theta_i)| of every non-delta lobe at wi, and each lobe's part of the sampling
    // density (lobe choice included).
    Spectrum evalLobes(const Vec3& wi, float (&lobePdfW)[kLobeCount]) const;
    // The GGX lobes at local wi (reflection: wi.z > 0, transmission: wi.z < 0).
    Spectrum evalReflection(const Vec3& wiLocal, float (&lobePdfW)[kLobeCount]) const;
    Spectrum evalTransmission(const Vec3& wiLocal, float (&lobePdfW)[kLobeCount]) const;
    // The specular lobe's Fresnel factor at cos(wo, h).
    Spectrum specularFresnel(float cosOH) const;

    const Material& m_;
    Bsdf smooth_;
    bool microfacet_;  // the material has GGX lobes: otherwise smooth_ is all
    Ggx ggx_{kMinGgxAlpha};
    Vec3 woLocal_;     // in smooth_'s shading frame, woLocal_.z > 0 when a GGX lobe is on
    float rootO_ = 0.0f;  // ggx_.root(woLocal_)
    float eta_ = 1.0f;    // dielectric: index on the far side of the surface over wo's side
    Spectrum specularF0_{0.0f};  // metallic-roughness: Schlick's F0
    Spectrum base_{0.0f};        // metallic-roughness: (1 - metallic) kd
    float lobeProb_[kLobeCount] = {};
    float totalWeight_ = 0.0f;
    float continuation_;
};

}  // namespace rt
