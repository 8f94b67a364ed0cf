// Vectors, colours and the few scalar helpers every module shares.
// Conventions: right-handed world, radiance in linear RGB (no spectral sampling).
#pragma once
#include <glm/glm.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

namespace rt {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using DVec3 = glm::dvec3;
using Spectrum = glm::vec3;  // linear RGB radiance, irradiance, or a reflectance

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 1.0f / kPi;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

inline float maxComponent(const Vec3& v) { return std::fmax(v.x, std::fmax(v.y, v.z)); }
inline float average(const Spectrum& s) { return (s.x + s.y + s.z) * (1.0f / 3.0f); }
inline bool isBlack(const Spectrum& s) { return s.x == 0.0f && s.y == 0.0f && s.z == 0.0f; }
inline bool isFinite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline float sqr(float x) { return x * x; }

// Mirror reflection of w about n (both unit, w pointing away from the surface).
inline Vec3 reflect(const Vec3& w, const Vec3& n) { return 2.0f * glm::dot(w, n) * n - w; }

}  // namespace rt
