// Warping functions from [0,1)^2 to directions and points, each with its density.
// Densities over directions are per unit solid angle (pdfW); over areas, per unit area.
#pragma once
#include "core/math.h"

namespace rt {

// Cosine-weighted hemisphere around +z (Malley's method on a concentric disk).
Vec3 sampleCosineHemisphere(Vec2 u);
inline float cosineHemispherePdfW(float cosTheta) { return cosTheta > 0.0f ? cosTheta * kInvPi : 0.0f; }

// Uniform hemisphere around +z.
Vec3 sampleUniformHemisphere(Vec2 u);
inline float uniformHemispherePdfW() { return 0.5f * kInvPi; }

// Uniform sphere.
Vec3 sampleUniformSphere(Vec2 u);
inline float uniformSpherePdfW() { return 0.25f * kInvPi; }

// Shirley's concentric map of the square onto the unit disk.
Vec2 sampleConcentricDisk(Vec2 u);

// Uniform point on a triangle, returned as barycentrics (b1, b2) of v1 and v2.
Vec2 sampleUniformTriangle(Vec2 u);

// Power-cosine lobe cos^n(alpha) around +z, pdf (n+1)/(2pi) cos^n(alpha).
// Stable for n up to 1e5 and beyond: 1 - cos(alpha) comes from expm1, not from a
// difference of nearly equal numbers.
Vec3 samplePowerCosine(Vec2 u, float exponent);
float powerCosinePdfW(float cosAlpha, float exponent);

}  // namespace rt
