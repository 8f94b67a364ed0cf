// One lane of plain C++: the scalar build (RT_SIMD_SCALAR) and targets without a
// SIMD unit we support. Included through platform/simd.h only; semantics there.
#pragma once
#include <cstdint>

namespace platform {

constexpr int kSimdWidth = 1;
constexpr const char* kSimdName = "scalar";

struct vmask {
    bool m;

    uint32_t bits() const { return m ? 1u : 0u; }
    static vmask fromBits(uint32_t bits) { return {(bits & 1u) != 0}; }
};

inline vmask operator&(vmask a, vmask b) { return {a.m && b.m}; }
inline vmask operator|(vmask a, vmask b) { return {a.m || b.m}; }
inline vmask operator!(vmask a) { return {!a.m}; }

struct vfloat {
    float v;

    vfloat() = default;
    vfloat(float x) : v(x) {}  // broadcast
    static vfloat load(const float* p) { return {*p}; }
    static vfloat loadBytes(const uint8_t* p) { return {static_cast<float>(*p)}; }
    void store(float* p) const { *p = v; }
};

inline vfloat operator+(vfloat a, vfloat b) { return {a.v + b.v}; }
inline vfloat operator-(vfloat a, vfloat b) { return {a.v - b.v}; }
inline vfloat operator*(vfloat a, vfloat b) { return {a.v * b.v}; }
inline vfloat operator/(vfloat a, vfloat b) { return {a.v / b.v}; }
inline vfloat min(vfloat a, vfloat b) { return {a.v < b.v ? a.v : b.v}; }
inline vfloat max(vfloat a, vfloat b) { return {a.v > b.v ? a.v : b.v}; }

inline vmask operator<(vfloat a, vfloat b) { return {a.v < b.v}; }
inline vmask operator<=(vfloat a, vfloat b) { return {a.v <= b.v}; }
inline vmask operator>(vfloat a, vfloat b) { return {a.v > b.v}; }
inline vmask operator>=(vfloat a, vfloat b) { return {a.v >= b.v}; }
inline vmask operator==(vfloat a, vfloat b) { return {a.v == b.v}; }

inline vfloat select(vmask m, vfloat a, vfloat b) { return {m.m ? a.v : b.v}; }
inline float reduceMin(vfloat a) { return a.v; }
inline float reduceMax(vfloat a) { return a.v; }

}  // namespace platform
