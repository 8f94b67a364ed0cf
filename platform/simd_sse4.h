// Four lanes of SSE4.1; masks are lanes of all ones or all zeros. Included through
// platform/simd.h only; semantics there.
#pragma once
#include <smmintrin.h>

#include <cstdint>
#include <cstring>

namespace platform {

constexpr int kSimdWidth = 4;
constexpr const char* kSimdName = "sse4";

struct vmask {
    __m128 m;

    uint32_t bits() const { return static_cast<uint32_t>(_mm_movemask_ps(m)); }
    static vmask fromBits(uint32_t bits) {
        const __m128i laneBits = _mm_setr_epi32(1, 2, 4, 8);
        const __m128i set = _mm_and_si128(_mm_set1_epi32(static_cast<int>(bits)), laneBits);
        return {_mm_castsi128_ps(_mm_cmpeq_epi32(set, laneBits))};
    }
};

inline vmask operator&(vmask a, vmask b) { return {_mm_and_ps(a.m, b.m)}; }
inline vmask operator|(vmask a, vmask b) { return {_mm_or_ps(a.m, b.m)}; }
inline vmask operator!(vmask a) { return {_mm_xor_ps(a.m, _mm_castsi128_ps(_mm_set1_epi32(-1)))}; }

struct vfloat {
    __m128 v;

    vfloat() = default;
    vfloat(__m128 x) : v(x) {}
    vfloat(float x) : v(_mm_set1_ps(x)) {}  // broadcast
    static vfloat load(const float* p) { return _mm_load_ps(p); }
    static vfloat loadBytes(const uint8_t* p) {
        int32_t bytes;
        std::memcpy(&bytes, p, sizeof(bytes));
        return _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(bytes)));
    }
    void store(float* p) const { _mm_store_ps(p, v); }
};

inline vfloat operator+(vfloat a, vfloat b) { return _mm_add_ps(a.v, b.v); }
inline vfloat operator-(vfloat a, vfloat b) { return _mm_sub_ps(a.v, b.v); }
inline vfloat operator*(vfloat a, vfloat b) { return _mm_mul_ps(a.v, b.v); }
inline vfloat operator/(vfloat a, vfloat b) { return _mm_div_ps(a.v, b.v); }
// minps/maxps return the second operand unless the first compares below/above it.
inline vfloat min(vfloat a, vfloat b) { return _mm_min_ps(a.v, b.v); }
inline vfloat max(vfloat a, vfloat b) { return _mm_max_ps(a.v, b.v); }

inline vmask operator<(vfloat a, vfloat b) { return {_mm_cmplt_ps(a.v, b.v)}; }
inline vmask operator<=(vfloat a, vfloat b) { return {_mm_cmple_ps(a.v, b.v)}; }
inline vmask operator>(vfloat a, vfloat b) { return {_mm_cmpgt_ps(a.v, b.v)}; }
inline vmask operator>=(vfloat a, vfloat b) { return {_mm_cmpge_ps(a.v, b.v)}; }
inline vmask operator==(vfloat a, vfloat b) { return {_mm_cmpeq_ps(a.v, b.v)}; }

inline vfloat select(vmask m, vfloat a, vfloat b) { return _mm_blendv_ps(b.v, a.v, m.m); }

inline float reduceMin(vfloat a) {
    const __m128 m = _mm_min_ps(a.v, _mm_movehl_ps(a.v, a.v));
    return _mm_cvtss_f32(_mm_min_ss(m, _mm_movehdup_ps(m)));
}
inline float reduceMax(vfloat a) {
    const __m128 m = _mm_max_ps(a.v, _mm_movehl_ps(a.v, a.v));
    return _mm_cvtss_f32(_mm_max_ss(m, _mm_movehdup_ps(m)));
}

}  // namespace platform
