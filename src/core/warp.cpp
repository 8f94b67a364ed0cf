#include "core/warp.h"

#include "core/exp_log.h"
#include "core/trig.h"

namespace rt {

Vec2 sampleConcentricDisk(Vec2 u) {
    const Vec2 o = 2.0f * u - Vec2(1.0f);
    if (o.x == 0.0f && o.y == 0.0f) return Vec2(0.0f);
    // Shirley & Chiu 1997: the angle is (pi/4)(y/x), or pi/2 - (pi/4)(x/y), whose cosine
    // and sine are the sine and cosine of (pi/4)(x/y).
    if (std::fabs(o.x) > std::fabs(o.y)) {
        const SinCos a = sinCosQuarterPi((kPi / 4.0f) * (o.y / o.x));
        return o.x * Vec2(a.cos, a.sin);
    }
    const SinCos a = sinCosQuarterPi((kPi / 4.0f) * (o.x / o.y));
    return o.y * Vec2(a.sin, a.cos);
}

Vec3 sampleCosineHemisphere(Vec2 u) {
    const Vec2 d = sampleConcentricDisk(u);
    const float z = std::sqrt(maxOf(0.0f, 1.0f - d.x * d.x - d.y * d.y));
    return Vec3(d.x, d.y, z);
}

Vec3 sampleUniformHemisphere(Vec2 u) {
    const float z = u.x;
    const float r = std::sqrt(maxOf(0.0f, 1.0f - z * z));
    const SinCos phi = sinCosTurns(u.y);
    return Vec3(r * phi.cos, r * phi.sin, z);
}

Vec3 sampleUniformSphere(Vec2 u) {
    const float z = 1.0f - 2.0f * u.x;
    const float r = std::sqrt(maxOf(0.0f, 1.0f - z * z));
    const SinCos phi = sinCosTurns(u.y);
    return Vec3(r * phi.cos, r * phi.sin, z);
}

Vec2 sampleUniformTriangle(Vec2 u) {
    // Heitz, "A Low-Distortion Map Between Triangle and Square" (2019).
    float b0, b1;
    if (u.x < u.y) {
        b0 = u.x / 2.0f;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2.0f;
        b0 = u.x - b1;
    }
    return Vec2(b1, 1.0f - b0 - b1);
}

Vec3 samplePowerCosine(Vec2 u, float exponent) {
    // cos = (1-u)^(1/(n+1)); 1-u lies in (0,1] so the log is finite, and it is exact for
    // the samplers' values (multiples of 2^-24), so ln(1 - u) keeps log1p's accuracy.
    const float logU = flog(1.0f - u.x) / (exponent + 1.0f);
    const float cosAlpha = fexp(logU);
    const float oneMinusCos = -fexpm1(logU);
    const float sinAlpha = std::sqrt(maxOf(0.0f, oneMinusCos * (1.0f + cosAlpha)));
    const SinCos phi = sinCosTurns(u.y);
    return Vec3(sinAlpha * phi.cos, sinAlpha * phi.sin, cosAlpha);
}

float powerCosinePdfW(float cosAlpha, float exponent) {
    if (cosAlpha <= 0.0f) return 0.0f;
    return (exponent + 1.0f) * (0.5f * kInvPi) * fpow(cosAlpha, exponent);
}

}  // namespace rt
