// Scattering at one surface point, for the material model in scene/scene.h.
//
// Conventions (written once, used everywhere):
//   - all directions are unit, in world space, and point AWAY from the surface;
//   - wo points toward the viewer (the previous path vertex), wi toward the next
//     vertex or the light;
//   - pdfW is a density per unit solid angle; for a delta lobe it is the discrete
//     probability of having chosen that lobe (no density exists);
//   - "weight" of a sample is f(wi, wo) |cos(theta_i)| / pdfW, the factor the path
//     throughput is multiplied by.
// Diffuse and Phong lobes reflect only when wi and wo lie on the same side of the
// geometric normal (no light leaks); mirror and glass work from both sides.
//   - "same side": cos > 1e-6 with the geometric normal flipped to wo's side; when wo
//     itself is that close to the tangent plane, diffuse and Phong are off (probability 0);
//   - the shading normal is flipped to the side of that flipped geometric normal, and
//     cos(theta_i) in eval is |dot(wi, shading normal)|;
//   - a lobe's sample on the wrong side of the geometric surface is absorbed (sample()
//     returns false, pdf() is zero there): no lobe is renormalised for the cut.
#pragma once
#include "core/frame.h"
#include "core/math.h"
#include "scene/scene.h"

namespace rt {

// Threshold of the reference renderer (SmallVCM bsdf.hxx EPS_COSINE): a direction this
// close to the tangent plane counts as the other side.
constexpr float kEpsCosine = 1e-6f;

// The side of a surface wo sees, as every BSDF here works it out (conventions above).
struct SurfaceSide {
    bool outside;           // wo on the front side of the un-flipped geometric normal
    float cosGeometric;     // dot(wo, un-flipped geometric normal)
    Vec3 geometricNormal;   // flipped to the side of wo
    Frame frame;            // shading frame, normal flipped to the side of geometricNormal

    SurfaceSide(const Vec3& ng, const Vec3& ns, const Vec3& wo) : cosGeometric(glm::dot(wo, ng)) {
        outside = cosGeometric >= 0.0f;
        geometricNormal = outside ? ng : -ng;
        frame = Frame(glm::dot(ns, geometricNormal) < 0.0f ? -ns : ns);
    }
};

struct BsdfSample {
    Vec3 wi;
    Spectrum weight{0.0f};
    float pdfW = 0.0f;
    bool delta = false;
};

class Bsdf {
public:
    // geometricNormal and shadingNormal are unit; they may face either way, the
    // Bsdf works out the side from wo. withoutMicrofacet leaves out what MicrofacetBsdf
    // (material/microfacet_bsdf.h) renders itself: a rough km, and kd of a
    // metallic-roughness material. Without it they are the smooth km and a diffuse kd.
    Bsdf(const Material& material, const Vec3& geometricNormal, const Vec3& shadingNormal,
         const Vec3& wo, bool withoutMicrofacet = false);

    // f(wi, wo) |cos(theta_i)| summed over the non-delta lobes; *pdfW (if given) is the
    // density with which sample() returns wi through a non-delta lobe, lobe choice included.
    Spectrum eval(const Vec3& wi, float* pdfW = nullptr) const;
    float pdf(const Vec3& wi) const;

    // uLobe picks the lobe, u the direction. Returns false when the sample is absorbed
    // (no lobe, or a direction below the surface).
    bool sample(float uLobe, Vec2 u, BsdfSample& out) const;

    // Whether some lobe is not a delta: only then can light sampling reach it.
    bool hasNonDelta() const { return lobeProb_[kDiffuse] + lobeProb_[kPhong] > 0.0f; }
    bool isBlack() const { return totalWeight_ <= 0.0f; }
    // The sum of the lobes' selection weights (the largest reflectance of each).
    float selectionWeight() const { return totalWeight_; }

    // The reflectance rho used as the Russian-roulette survival probability of the
    // lecture: max over channels of kd + ks + km, at most 1.
    float continuationProbability() const { return continuation_; }

    const Frame& frame() const { return frame_; }
    const Vec3& geometricNormal() const { return geometricNormal_; }  // flipped to the side of wo
    bool outside() const { return outside_; }  // wo on the front side of the un-flipped geometric normal

private:
    enum Lobe { kDiffuse, kPhong, kSpecular, kLobeCount };
    static constexpr int kNonDeltaLobes = kSpecular;

    // f |cos(theta_i)| of the non-delta lobes at wi, and the part of the sampling density
    // each of them contributes (lobe choice included): pdf() is the sum of lobePdfW.
    Spectrum evalNonDelta(const Vec3& wi, float (&lobePdfW)[kNonDeltaLobes]) const;
    bool sampleSpecular(float uChoice, BsdfSample& out) const;

    const Material& m_;
    Vec3 wo_;
    Frame frame_;           // shading frame, normal flipped to the side of geometricNormal_
    Vec3 geometricNormal_;  // flipped to the side of wo
    Vec3 mirrorDir_;        // R = reflect(wo, shading normal), the Phong lobe's axis (set only when it has one)
    bool outside_;          // wo on the front side of the un-flipped geometric normal
    float lobeProb_[kLobeCount];
    float totalWeight_;
    float continuation_;
};

}  // namespace rt
