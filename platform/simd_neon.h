// Four lanes of AArch64 NEON; masks are lanes of all ones or all zeros. NEON's own
// min/max propagate NaN, so min and max are a compare and a select here, which gives
// the x86 semantics platform/simd.h promises. Included through platform/simd.h only.
#pragma once
#include <arm_neon.h>

#include <cstdint>
#include <cstring>

namespace platform {

constexpr int kSimdWidth = 4;
constexpr const char* kSimdName = "neon";

struct vmask {
    uint32x4_t m;

    uint32_t bits() const {
        const uint32_t laneBitsInit[4] = {1, 2, 4, 8};
        return vaddvq_u32(vandq_u32(m, vld1q_u32(laneBitsInit)));
    }
    static vmask fromBits(uint32_t bits) {
        const uint32_t laneBitsInit[4] = {1, 2, 4, 8};
        const uint32x4_t laneBits = vld1q_u32(laneBitsInit);
        return {vceqq_u32(vandq_u32(vdupq_n_u32(bits), laneBits), laneBits)};
    }
};

inline vmask operator&(vmask a, vmask b) { return {vandq_u32(a.m, b.m)}; }
inline vmask operator|(vmask a, vmask b) { return {vorrq_u32(a.m, b.m)}; }
inline vmask operator!(vmask a) { return {vmvnq_u32(a.m)}; }

struct vfloat {
    float32x4_t v;

    vfloat() = default;
    vfloat(float32x4_t x) : v(x) {}
    vfloat(float x) : v(vdupq_n_f32(x)) {}  // broadcast
    static vfloat load(const float* p) { return vld1q_f32(p); }
    static vfloat loadBytes(const uint8_t* p) {
        uint32_t bytes;
        std::memcpy(&bytes, p, sizeof(bytes));
        const uint16x8_t wide = vmovl_u8(vcreate_u8(bytes));
        return vcvtq_f32_u32(vmovl_u16(vget_low_u16(wide)));
    }
    void store(float* p) const { vst1q_f32(p, v); }
};

inline vfloat operator+(vfloat a, vfloat b) { return vaddq_f32(a.v, b.v); }
inline vfloat operator-(vfloat a, vfloat b) { return vsubq_f32(a.v, b.v); }
inline vfloat operator*(vfloat a, vfloat b) { return vmulq_f32(a.v, b.v); }
inline vfloat operator/(vfloat a, vfloat b) { return vdivq_f32(a.v, b.v); }
inline vfloat min(vfloat a, vfloat b) { return vbslq_f32(vcltq_f32(a.v, b.v), a.v, b.v); }
inline vfloat max(vfloat a, vfloat b) { return vbslq_f32(vcgtq_f32(a.v, b.v), a.v, b.v); }

inline vmask operator<(vfloat a, vfloat b) { return {vcltq_f32(a.v, b.v)}; }
inline vmask operator<=(vfloat a, vfloat b) { return {vcleq_f32(a.v, b.v)}; }
inline vmask operator>(vfloat a, vfloat b) { return {vcgtq_f32(a.v, b.v)}; }
inline vmask operator>=(vfloat a, vfloat b) { return {vcgeq_f32(a.v, b.v)}; }
inline vmask operator==(vfloat a, vfloat b) { return {vceqq_f32(a.v, b.v)}; }

inline vfloat select(vmask m, vfloat a, vfloat b) { return vbslq_f32(m.m, a.v, b.v); }
inline float reduceMin(vfloat a) { return vminvq_f32(a.v); }
inline float reduceMax(vfloat a) { return vmaxvq_f32(a.v); }

}  // namespace platform
