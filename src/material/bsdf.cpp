#include "material/bsdf.h"

#include "core/warp.h"
#include "material/fresnel.h"
#include "material/lobe_choice.h"

namespace rt {

namespace {

// Threshold of the reference renderer (SmallVCM bsdf.hxx EPS_PHONG): the Phong lobe is
// zero at or below this cosine to its axis.
constexpr float kEpsPhong = 1e-3f;

}  // namespace

Bsdf::Bsdf(const Material& material, const Vec3& geometricNormal, const Vec3& shadingNormal,
           const Vec3& wo, bool withoutMicrofacet)
    : m_(material), wo_(wo) {
    const SurfaceSide side(geometricNormal, shadingNormal, wo);
    const float cosGeometric = side.cosGeometric;
    outside_ = side.outside;
    geometricNormal_ = side.geometricNormal;
    frame_ = side.frame;

    // Selection proportional to each lobe's largest reflectance (SmallVCM
    // GetComponentProbabilities without the Fresnel split, which sampleSpecular does).
    const bool glossyOn = std::fabs(cosGeometric) > kEpsCosine;
    const bool withKd = !(withoutMicrofacet && m_.metallicRoughness());
    const bool withKm = !(withoutMicrofacet && m_.roughSpecular());
    float lobeWeight[kLobeCount];
    lobeWeight[kDiffuse] = glossyOn && withKd ? maxOf(0.0f, maxComponent(m_.kd)) : 0.0f;
    lobeWeight[kPhong] = glossyOn ? maxOf(0.0f, maxComponent(m_.ks)) : 0.0f;
    lobeWeight[kSpecular] = withKm ? maxOf(0.0f, maxComponent(m_.km)) : 0.0f;
    totalWeight_ = lobeWeight[kDiffuse] + lobeWeight[kPhong] + lobeWeight[kSpecular];
    for (int l = 0; l < kLobeCount; ++l)
        lobeProb_[l] = totalWeight_ > 0.0f ? lobeWeight[l] / totalWeight_ : 0.0f;

    const Spectrum rho = (withKd ? m_.kd : Spectrum(0.0f)) + m_.ks + (withKm ? m_.km : Spectrum(0.0f));
    continuation_ = minOf(1.0f, maxOf(0.0f, maxComponent(rho)));
    // Only the Phong lobe uses its axis.
    if (lobeProb_[kPhong] > 0.0f) mirrorDir_ = glm::normalize(reflect(wo, frame_.n));
}

Spectrum Bsdf::evalNonDelta(const Vec3& wi, float (&lobePdfW)[kNonDeltaLobes]) const {
    lobePdfW[kDiffuse] = 0.0f;
    lobePdfW[kPhong] = 0.0f;
    if (!hasNonDelta() || glm::dot(wi, geometricNormal_) <= kEpsCosine) return Spectrum(0.0f);

    const float cosShading = glm::dot(wi, frame_.n);
    Spectrum f(0.0f);
    // The diffuse lobe lives in the shading hemisphere, where its sampling density
    // does: otherwise BSDF sampling alone could never find light that eval promises.
    if (lobeProb_[kDiffuse] > 0.0f && cosShading > 0.0f) {
        f += m_.kd * kInvPi;
        lobePdfW[kDiffuse] = lobeProb_[kDiffuse] * cosineHemispherePdfW(cosShading);
    }
    if (lobeProb_[kPhong] > 0.0f) {
        // cos = 1 - |R - wi|^2 / 2: near the axis the chord keeps the digits that
        // dot(R, wi) loses, and cos^n with n up to 1e5 needs them.
        const Vec3 chord = mirrorDir_ - wi;
        const float cosR = 1.0f - 0.5f * glm::dot(chord, chord);
        if (cosR > kEpsPhong) {
            const float lobePdf = powerCosinePdfW(cosR, m_.ns);
            lobePdfW[kPhong] = lobeProb_[kPhong] * lobePdf;
            // ks (n+2)/(2 pi) cos^n = ks (n+2)/(n+1) times the lobe's sampling density.
            f += m_.ks * ((m_.ns + 2.0f) / (m_.ns + 1.0f) * lobePdf);
        }
    }
    return f * std::fabs(cosShading);
}

Spectrum Bsdf::eval(const Vec3& wi, float* pdfW) const {
    float lobePdfW[kNonDeltaLobes];
    const Spectrum value = evalNonDelta(wi, lobePdfW);
    if (pdfW) *pdfW = lobePdfW[kDiffuse] + lobePdfW[kPhong];
    return value;
}

float Bsdf::pdf(const Vec3& wi) const {
    float pdfW;
    eval(wi, &pdfW);
    return pdfW;
}

bool Bsdf::sample(float uLobe, Vec2 u, BsdfSample& out) const {
    if (isBlack()) return false;
    float lobeStart;
    const int lobe = chooseLobe(lobeProb_, uLobe, lobeStart);
    if (lobe == kSpecular) return sampleSpecular(withinLobe(uLobe, lobeStart, lobeProb_[kSpecular]), out);

    const Vec3 wi = lobe == kDiffuse ? frame_.toWorld(sampleCosineHemisphere(u))
                                     : Frame(mirrorDir_).toWorld(samplePowerCosine(u, m_.ns));
    float lobePdfW[kNonDeltaLobes];
    const Spectrum value = evalNonDelta(wi, lobePdfW);
    // Zero density for the lobe that drew wi: below the surface or outside the lobe's
    // support, where pdf() says no sample arrives. Absorbed.
    if (!(lobePdfW[lobe] > 0.0f)) return false;
    // One-sample MIS over the lobes (balance heuristic, Veach 1997 sec. 9.2.4): the
    // mixture density makes the weight independent of which lobe drew wi.
    const float pdfW = lobePdfW[kDiffuse] + lobePdfW[kPhong];
    out.wi = wi;
    out.pdfW = pdfW;
    out.weight = value / pdfW;
    out.delta = false;
    return true;
}

bool Bsdf::sampleSpecular(float uChoice, BsdfSample& out) const {
    const Vec3& n = frame_.n;
    const float cosO = maxOf(0.0f, glm::dot(wo_, n));
    Spectrum weight = m_.km / lobeProb_[kSpecular];
    float choiceProb = 1.0f;
    bool refracted = false;
    Vec3 wi = reflect(wo_, n);
    if (m_.ior > 0.0f) {
        // Choose reflection with probability F, so the weight is km (times the radiance
        // scaling for refraction) over the lobe's selection probability.
        const float eta = outside_ ? m_.ior : 1.0f / m_.ior;  // eta_wi side / eta_wo side
        float cosT;
        const float fresnel = fresnelDielectric(cosO, eta, cosT);
        if (uChoice < fresnel) {
            choiceProb = fresnel;
        } else {
            choiceProb = 1.0f - fresnel;
            refracted = true;
            wi = refract(wo_, n, eta, cosO, cosT);
            // Radiance, not importance: L scales by (eta_wo / eta_wi)^2 (Veach 1997 sec. 5.2).
            weight /= eta * eta;
        }
    }
    // A shading normal can tilt either direction onto the wrong side of the surface.
    const float cosGeometric = glm::dot(wi, geometricNormal_);
    if (refracted ? cosGeometric >= 0.0f : cosGeometric <= 0.0f) return false;
    out.wi = wi;
    out.pdfW = lobeProb_[kSpecular] * choiceProb;
    out.weight = weight;
    out.delta = true;
    return true;
}

}  // namespace rt
