// Vectors, colours and the few scalar helpers every module shares.
// Conventions: right-handed world, radiance in linear RGB (no spectral sampling).
#pragma once
#include <glm/glm.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace rt {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using DVec3 = glm::dvec3;
using Spectrum = glm::vec3;  // linear RGB radiance, irradiance, or a reflectance

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 1.0f / kPi;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// std::fmax's and std::fmin's results (a NaN operand is passed over; of two equal values,
// b, as x86's maxss/minss and glibc give) without the library calls they are at -O2.
inline float maxOf(float a, float b) { return a > b || b != b ? a : b; }
inline float minOf(float a, float b) { return a < b || b != b ? a : b; }
inline float maxComponent(const Vec3& v) { return maxOf(v.x, maxOf(v.y, v.z)); }
inline float average(const Spectrum& s) { return (s.x + s.y + s.z) * (1.0f / 3.0f); }
inline bool isBlack(const Spectrum& s) { return s.x == 0.0f && s.y == 0.0f && s.z == 0.0f; }
inline bool isFinite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline float sqr(float x) { return x * x; }

// A float's bits and back.
inline uint32_t floatToBits(float f) {
    uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    return b;
}
inline float bitsToFloat(uint32_t b) {
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
}

// std::nextafter(x, +-infinity) without its library call (pbrt-v3 sec. 3.9.1): the
// neighbouring float above or below x; infinities toward themselves stay.
inline float nextFloatUp(float x) {
    if (x == kInfinity) return x;
    if (x == 0.0f) x = 0.0f;  // -0 steps up as +0
    const uint32_t bits = floatToBits(x);
    return bitsToFloat(x >= 0.0f ? bits + 1 : bits - 1);
}
inline float nextFloatDown(float x) { return -nextFloatUp(-x); }

// Mirror reflection of w about n (both unit, w pointing away from the surface).
inline Vec3 reflect(const Vec3& w, const Vec3& n) { return 2.0f * glm::dot(w, n) * n - w; }

}  // namespace rt
