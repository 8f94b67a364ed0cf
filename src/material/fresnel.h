// Smooth dielectric interface: exact unpolarised Fresnel reflectance and Snell refraction.
// Both take the direction on the incident side and the normal on that same side, and
//   eta = index on the far side / index on the incident side.
#pragma once
#include "core/math.h"

namespace rt {

// Fresnel equations for unpolarised light, F = (rs^2 + rp^2) / 2 (Born & Wolf, Principles
// of Optics, sec. 1.5.2; pbrt-v4 FrDielectric). cosThetaI is clamped to [0, 1]; cosThetaT
// receives the cosine of the refracted direction (0 under total internal reflection, F = 1).
// Stable at grazing incidence: cosThetaI = 0 gives rs = rp = -1, F = 1, with no 0/0, because
// cosThetaT >= 2^-12 whenever there is a transmitted ray.
inline float fresnelDielectric(float cosThetaI, float eta, float& cosThetaT) {
    cosThetaI = minOf(1.0f, maxOf(0.0f, cosThetaI));
    const float sin2ThetaT = maxOf(0.0f, 1.0f - cosThetaI * cosThetaI) / (eta * eta);  // Snell
    if (sin2ThetaT >= 1.0f) {
        cosThetaT = 0.0f;
        return 1.0f;
    }
    cosThetaT = std::sqrt(1.0f - sin2ThetaT);
    const float rs = (cosThetaI - eta * cosThetaT) / (cosThetaI + eta * cosThetaT);
    const float rp = (eta * cosThetaI - cosThetaT) / (eta * cosThetaI + cosThetaT);
    return 0.5f * (rs * rs + rp * rp);
}

// The refracted direction of w (unit, pointing away from the surface on the side n points
// to), given the cosines fresnelDielectric returned: it points away on the other side, with
// sin(theta_t) = sin(theta_i) / eta (pbrt-v4 Refract). Not for total internal reflection.
inline Vec3 refract(const Vec3& w, const Vec3& n, float eta, float cosThetaI, float cosThetaT) {
    return -w / eta + (cosThetaI / eta - cosThetaT) * n;
}

}  // namespace rt
