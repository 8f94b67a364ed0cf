#include "material/microfacet_bsdf.h"

#include "core/warp.h"
#include "material/fresnel.h"
#include "material/lobe_choice.h"

namespace rt {

namespace {

// F0 of glTF's dielectric base (ior 1.5): ((1.5 - 1) / (1.5 + 1))^2.
constexpr float kDielectricF0 = 0.04f;

}  // namespace

MicrofacetBsdf::MicrofacetBsdf(const Material& material, const Vec3& geometricNormal, const Vec3& shadingNormal,
                               const Vec3& wo)
    : m_(material), smooth_(material, geometricNormal, shadingNormal, wo, true), microfacet_(material.microfacet()),
      continuation_(smooth_.continuationProbability()) {
    if (!microfacet_) return;
    ggx_.alpha = ggxAlpha(m_.roughness);
    woLocal_ = frame().toLocal(wo);
    rootO_ = ggx_.root(woLocal_);
    const bool on = glm::dot(wo, smooth_.geometricNormal()) > kEpsCosine && woLocal_.z > kEpsCosine;

    // Selection weights: each lobe's largest reflectance, the specular one's Fresnel at wo.
    float weight[kLobeCount] = {smooth_.selectionWeight(), 0.0f, 0.0f, 0.0f};
    Spectrum rho(0.0f);  // the GGX lobes' reflectance, estimated so, for the roulette
    if (on && m_.metallicRoughness()) {
        const float metal = minOf(1.0f, m_.metallic);
        specularF0_ = Spectrum(kDielectricF0 * (1.0f - metal)) + m_.kd * metal;
        base_ = m_.kd * (1.0f - metal);
        const Spectrum fresnelO = fresnelSchlick(specularF0_, woLocal_.z);
        weight[kBase] = maxOf(0.0f, maxComponent(base_));
        weight[kSpecular] = maxComponent(fresnelO);
        rho = base_ + fresnelO;
    } else if (on) {
        (m_.ior > 0.0f ? weight[kDielectric] : weight[kSpecular]) = maxOf(0.0f, maxComponent(m_.km));
        if (m_.ior > 0.0f) eta_ = smooth_.outside() ? m_.ior : 1.0f / m_.ior;  // eta_wi side / eta_wo side
        rho = m_.km;
    }
    for (float w : weight) totalWeight_ += w;
    for (int l = 0; l < kLobeCount; ++l) lobeProb_[l] = totalWeight_ > 0.0f ? weight[l] / totalWeight_ : 0.0f;
    continuation_ = minOf(1.0f, continuation_ + maxOf(0.0f, maxComponent(rho)));
}

Spectrum MicrofacetBsdf::specularFresnel(float cosOH) const {
    return m_.metallicRoughness() ? fresnelSchlick(specularF0_, cosOH) : m_.km;
}

Spectrum MicrofacetBsdf::evalReflection(const Vec3& wi, float (&lobePdfW)[kLobeCount]) const {
    const Vec3 sum = woLocal_ + wi;
    const float lengthSq = glm::dot(sum, sum);
    if (!(lengthSq > 0.0f)) return Spectrum(0.0f);
    const Vec3 h = sum / std::sqrt(lengthSq);
    const float cosOH = glm::dot(woLocal_, h);  // = cos(wi, h)
    Spectrum f(0.0f);
    if (lobeProb_[kBase] > 0.0f) {
        // glTF's fresnel_mix: the base gets what the dielectric layer does not reflect.
        f += base_ * (kInvPi * (1.0f - kDielectricF0) * (1.0f - schlickWeight(cosOH)) * wi.z);
        lobePdfW[kBase] = lobeProb_[kBase] * cosineHemispherePdfW(wi.z);
    }
    if (lobeProb_[kSpecular] > 0.0f || lobeProb_[kDielectric] > 0.0f) {
        const float d = ggx_.d(h);
        // F D G2 / (4 cos_o) with G2 = 2 cos_o cos_i / (root_o cos_i + root_i cos_o) (ggx.h).
        const float dG2Cos = d * wi.z / (2.0f * (rootO_ * wi.z + ggx_.root(wi) * woLocal_.z));
        // D_wo(h) / (4 wo.h), the Jacobian of reflection (Walter et al. 2007 eq. 14).
        const float reflectionPdf = d / (2.0f * (woLocal_.z + rootO_));
        if (lobeProb_[kSpecular] > 0.0f) {
            f += specularFresnel(cosOH) * dG2Cos;
            lobePdfW[kSpecular] = lobeProb_[kSpecular] * reflectionPdf;
        } else {
            float cosT;
            const float fresnel = fresnelDielectric(cosOH, eta_, cosT);
            f += m_.km * (fresnel * dG2Cos);
            lobePdfW[kDielectric] = lobeProb_[kDielectric] * fresnel * reflectionPdf;
        }
    }
    return f;
}

Spectrum MicrofacetBsdf::evalTransmission(const Vec3& wi, float (&lobePdfW)[kLobeCount]) const {
    // The generalised half vector of refraction, on wo's side (Walter et al. 2007 eq. 16).
    Vec3 h = wi * eta_ + woLocal_;
    const float lengthSq = glm::dot(h, h);
    if (!(lengthSq > 0.0f)) return Spectrum(0.0f);
    h /= std::sqrt(lengthSq);
    if (h.z < 0.0f) h = -h;
    const float cosOH = glm::dot(woLocal_, h), cosIH = glm::dot(wi, h);
    // Microfacets facing away from either direction refract nothing.
    if (!(cosOH > 0.0f) || !(cosIH < 0.0f)) return Spectrum(0.0f);
    float cosT;
    const float transmitted = 1.0f - fresnelDielectric(cosOH, eta_, cosT);
    if (!(transmitted > 0.0f)) return Spectrum(0.0f);
    const float d = ggx_.d(h);
    // dwh/dwi = |wi.h| / (wi.h + wo.h / eta)^2 (Walter et al. 2007 eq. 17, pbrt-v4 DielectricBxDF).
    const float root = cosIH + cosOH / eta_;
    const float jacobian = -cosIH / (root * root);
    // f |cos_i| = km (1 - F) D G2 |wi.h| |wo.h| / (denominator |cos_o|), over eta^2 for radiance.
    const float value = transmitted * d * ggx_.g2(woLocal_, wi) * cosOH * jacobian / (woLocal_.z * eta_ * eta_);
    lobePdfW[kDielectric] = lobeProb_[kDielectric] * transmitted * ggx_.visiblePdf(woLocal_, h) * jacobian;
    return m_.km * value;
}

Spectrum MicrofacetBsdf::evalLobes(const Vec3& wi, float (&lobePdfW)[kLobeCount]) const {
    for (float& p : lobePdfW) p = 0.0f;
    Spectrum f(0.0f);
    if (lobeProb_[kSmooth] > 0.0f) {
        float smoothPdfW;
        f = smooth_.eval(wi, &smoothPdfW);
        lobePdfW[kSmooth] = lobeProb_[kSmooth] * smoothPdfW;
    }
    if (lobeProb_[kSmooth] >= 1.0f) return f;
    const float cosGeometric = glm::dot(wi, smooth_.geometricNormal());
    const Vec3 wiLocal = frame().toLocal(wi);
    if (cosGeometric > kEpsCosine && wiLocal.z > 0.0f)
        f += evalReflection(wiLocal, lobePdfW);
    else if (cosGeometric < -kEpsCosine && wiLocal.z < 0.0f && lobeProb_[kDielectric] > 0.0f)
        f += evalTransmission(wiLocal, lobePdfW);
    return f;
}

Spectrum MicrofacetBsdf::eval(const Vec3& wi, float* pdfW) const {
    if (!microfacet_) return smooth_.eval(wi, pdfW);
    float lobePdfW[kLobeCount];
    const Spectrum value = evalLobes(wi, lobePdfW);
    if (pdfW) *pdfW = lobePdfW[kSmooth] + lobePdfW[kBase] + lobePdfW[kSpecular] + lobePdfW[kDielectric];
    return value;
}

bool MicrofacetBsdf::sample(float uLobe, Vec2 u, BsdfSample& out) const {
    if (!microfacet_) return smooth_.sample(uLobe, u, out);
    if (isBlack()) return false;
    float lobeStart;
    const int lobe = chooseLobe(lobeProb_, uLobe, lobeStart);
    const float uChoice = withinLobe(uLobe, lobeStart, lobeProb_[lobe]);

    Vec3 wi;
    if (lobe == kSmooth) {
        if (!smooth_.sample(uChoice, u, out)) return false;
        if (out.delta) {
            out.pdfW *= lobeProb_[kSmooth];
            out.weight /= lobeProb_[kSmooth];
            return true;
        }
        wi = out.wi;
    } else if (lobe == kBase) {
        wi = frame().toWorld(sampleCosineHemisphere(u));
    } else {
        Vec3 m;
        if (!ggx_.sampleVisible(woLocal_, u, m)) return false;
        Vec3 wiLocal = reflect(woLocal_, m);
        bool refracted = false;
        if (lobe == kDielectric) {
            // Reflect with probability F(wo.m), else refract through m.
            const float cosOM = glm::dot(woLocal_, m);
            float cosT;
            refracted = uChoice >= fresnelDielectric(cosOM, eta_, cosT);
            if (refracted) wiLocal = refract(woLocal_, m, eta_, cosOM, cosT);
        }
        // A microfacet can send wi to the other side of the macro surface, where eval
        // reads wi as the other event (through another microfacet normal): absorbed.
        if (refracted ? wiLocal.z >= 0.0f : wiLocal.z <= 0.0f) return false;
        wi = frame().toWorld(wiLocal);
    }
    float lobePdfW[kLobeCount];
    const Spectrum value = evalLobes(wi, lobePdfW);
    // Zero density for the lobe that drew wi: on the wrong side, or a microfacet facing
    // away. Absorbed, as in Bsdf::sample.
    if (!(lobePdfW[lobe] > 0.0f)) return false;
    const float pdfW = lobePdfW[kSmooth] + lobePdfW[kBase] + lobePdfW[kSpecular] + lobePdfW[kDielectric];
    out.wi = wi;
    out.pdfW = pdfW;
    out.weight = value / pdfW;
    out.delta = false;
    return true;
}

}  // namespace rt
