// The GGX (Trowbridge-Reitz) microfacet distribution, isotropic, in a local frame whose
// z axis is the macro normal: the normal distribution D, Smith's masking with the
// height-correlated G2, and sampling of the normals visible from a direction.
// Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces" (D, eq. 33);
// Heitz 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs"
// (Lambda, eq. 72; height-correlated G2, eq. 99); Heitz 2018, "Sampling the GGX
// Distribution of Visible Normals", in the spherical-cap form of Dupuy & Benyoub 2023,
// "Sound and Pixel-Accurate Sampling of the GGX Distribution of Visible Normals" (listing 3).
//
// Every quantity is written with the components of unit vectors, never with cos^2 or
// tan^2 of an angle: 1 - cos^2 loses all digits near the normal, where a smooth surface's
// lobe lives (alpha = 1e-4 puts the whole lobe within 1e-4 rad of it).
#pragma once
#include "core/math.h"
#include "core/trig.h"

namespace rt {

// The smallest alpha: below it a lobe is narrower than what a half vector built from two
// float directions can resolve (their rounding, ~1e-7 rad, must stay well under the lobe's
// width), and D's peak 1 / (pi alpha^2) nears 1e8.
constexpr float kMinGgxAlpha = 1e-4f;

// alpha = roughness^2, the glTF / Disney convention (glTF 2.0 spec, appendix B), kept at
// or above kMinGgxAlpha.
inline float ggxAlpha(float roughness) { return maxOf(kMinGgxAlpha, roughness * roughness); }

struct Ggx {
    float alpha;

    // D(m) for a unit m: alpha^2 / (pi (m.x^2 + m.y^2 + alpha^2 m.z^2)^2), that is
    // 1 / (pi alpha^2 cos^4 (1 + tan^2 / alpha^2)^2) (Walter et al. 2007 eq. 33); 0 below
    // the macro surface.
    float d(const Vec3& m) const {
        if (m.z <= 0.0f) return 0.0f;
        const float a2 = alpha * alpha;
        const float s = m.x * m.x + m.y * m.y + a2 * m.z * m.z;
        return a2 / (kPi * s * s);
    }

    // |w.z| (1 + 2 Lambda(w)) = sqrt(w.z^2 + alpha^2 (w.x^2 + w.y^2)) for a unit w, the
    // one root in Lambda(w) = (sqrt(1 + alpha^2 tan^2) - 1) / 2 (Heitz 2014 eq. 72).
    // With it G1(w) = 2 |w.z| / (|w.z| + root(w)).
    float root(const Vec3& w) const {
        return std::sqrt(w.z * w.z + alpha * alpha * (w.x * w.x + w.y * w.y));
    }

    // Height-correlated G2 = 1 / (1 + Lambda(wo) + Lambda(wi)) (Heitz 2014 eq. 99),
    // = 2 |zo| |zi| / (root(wo) |zi| + root(wi) |zo|).
    float g2(const Vec3& wo, const Vec3& wi) const {
        const float zo = std::fabs(wo.z), zi = std::fabs(wi.z);
        const float denom = root(wo) * zi + root(wi) * zo;
        return denom > 0.0f ? 2.0f * zo * zi / denom : 0.0f;
    }

    // Density of the normals visible from wo (wo.z > 0), D_wo(m) = G1(wo) max(0, wo.m) D(m)
    // / wo.z (Heitz 2018 eq. 1) = 2 max(0, wo.m) D(m) / (wo.z + root(wo)).
    float visiblePdf(const Vec3& wo, const Vec3& m) const {
        const float cosOM = glm::dot(wo, m);
        return cosOM > 0.0f ? 2.0f * cosOM * d(m) / (wo.z + root(wo)) : 0.0f;
    }

    // A normal m drawn with density visiblePdf(wo, m), for wo.z > 0. Dupuy & Benyoub 2023:
    // in the configuration stretched to alpha = 1, the visible normals are the points of the
    // unit sphere's cap that wo sees, shifted by wo; u picks one uniformly on the cap.
    // Returns false in the measure-zero case where the shifted point is the origin.
    bool sampleVisible(const Vec3& wo, Vec2 u, Vec3& m) const {
        const Vec3 v = glm::normalize(Vec3(alpha * wo.x, alpha * wo.y, wo.z));
        const SinCos phi = sinCosTurns(u.x);
        const float z = (1.0f - u.y) * (1.0f + v.z) - v.z;  // uniform in [-v.z, 1]
        const float sinTheta = std::sqrt(minOf(1.0f, maxOf(0.0f, 1.0f - z * z)));
        const Vec3 h = Vec3(sinTheta * phi.cos, sinTheta * phi.sin, z) + v;
        const Vec3 unstretched(alpha * h.x, alpha * h.y, maxOf(0.0f, h.z));
        const float lengthSq = glm::dot(unstretched, unstretched);
        if (!(lengthSq > 0.0f)) return false;
        m = unstretched / std::sqrt(lengthSq);
        return true;
    }
};

// Schlick's approximation of Fresnel reflectance, F0 + (1 - F0) (1 - cos)^5, cos clamped to
// [0, 1] (Schlick 1994; glTF 2.0 spec, appendix B).
inline float schlickWeight(float cosTheta) {
    const float c = 1.0f - minOf(1.0f, maxOf(0.0f, cosTheta));
    const float c2 = c * c;
    return c2 * c2 * c;
}
inline Spectrum fresnelSchlick(const Spectrum& f0, float cosTheta) {
    return f0 + (Spectrum(1.0f) - f0) * schlickWeight(cosTheta);
}

}  // namespace rt
