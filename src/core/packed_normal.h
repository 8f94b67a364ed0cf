// Unit vectors in 32 bits: the octahedral map with 16-bit signed coordinates (Cigolle
// et al. 2014, "A Survey of Efficient Representations for Independent Unit Vectors"),
// a third of a float vector's bytes. Packing picks the best of the four neighbouring
// grid points ("precise" in the survey), so the decoded direction is within
// kPackedNormalMaxAngle of the input (tests/packed_normal_test.cpp measures it over the
// sphere). Only +, -, *, /, sqrt and comparisons: the same bits on every target.
#pragma once
#include "core/math.h"

namespace rt {

struct PackedNormal {
    uint32_t bits = 0;
    bool operator==(const PackedNormal& o) const { return bits == o.bits; }
};

// Never packed (both coordinates -32768): marks "no normal" where one is expected.
constexpr PackedNormal kNoPackedNormal{0x80008000u};

// Radians (0.003 degrees). The worst measured is 4.3e-5, near the middle of a face: half a
// cell's diagonal (2.2e-5 of the square) magnified by up to sqrt(3) where the face is
// nearest the origin, since unfolding ends in a normalisation.
constexpr float kPackedNormalMaxAngle = 5e-5f;

namespace packed_normal_detail {

constexpr float kScale = 32767.0f;

inline float signNotZero(float v) { return v >= 0.0f ? 1.0f : -1.0f; }

// The octahedron's square [-1, 1]^2 back to a unit vector.
inline Vec3 unfold(float x, float y) {
    const float z = 1.0f - std::fabs(x) - std::fabs(y);
    // The lower half is folded over the square's corners.
    const float t = z < 0.0f ? -z : 0.0f;
    const Vec3 v(x - signNotZero(x) * t, y - signNotZero(y) * t, z);
    return v * (1.0f / std::sqrt(glm::dot(v, v)));  // one division, not three
}

inline PackedNormal pack(int32_t qx, int32_t qy) {
    return {uint32_t(uint16_t(int16_t(qx))) | (uint32_t(uint16_t(int16_t(qy))) << 16)};
}

}  // namespace packed_normal_detail

inline Vec3 unpackNormal(PackedNormal n) {
    using namespace packed_normal_detail;
    constexpr float kInverse = 1.0f / kScale;
    return unfold(float(int16_t(n.bits & 0xffffu)) * kInverse, float(int16_t(n.bits >> 16)) * kInverse);
}

// unit must be a finite unit vector.
inline PackedNormal packNormal(const Vec3& unit) {
    using namespace packed_normal_detail;
    const float l1 = std::fabs(unit.x) + std::fabs(unit.y) + std::fabs(unit.z);
    float x = unit.x / l1, y = unit.y / l1;
    if (unit.z < 0.0f) {
        const float fx = x;
        x = (1.0f - std::fabs(y)) * signNotZero(fx);
        y = (1.0f - std::fabs(fx)) * signNotZero(y);
    }
    const auto qx = int32_t(std::floor(x * kScale)), qy = int32_t(std::floor(y * kScale));
    PackedNormal best = pack(qx, qy);
    // Nearest by distance: a dot product of nearly equal unit vectors cannot tell them apart in float.
    float bestDistance = kInfinity;
    for (int32_t dy = 0; dy < 2; ++dy)
        for (int32_t dx = 0; dx < 2; ++dx) {
            const int32_t cx = qx + dx < 32767 ? qx + dx : 32767, cy = qy + dy < 32767 ? qy + dy : 32767;
            const PackedNormal candidate = pack(cx, cy);
            const Vec3 d = unpackNormal(candidate) - unit;
            if (glm::dot(d, d) < bestDistance) {
                bestDistance = glm::dot(d, d);
                best = candidate;
            }
        }
    return best;
}

}  // namespace rt
