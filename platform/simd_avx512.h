// Sixteen lanes of AVX-512F. Included through platform/simd.h only; semantics there.
#pragma once
// GCC 12 warns about the deliberately undefined pass-through operand inside its own
// AVX-512 intrinsics (GCC bug 105593); the warning is off for that header only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#else
#include <immintrin.h>
#endif

#include <cstdint>

namespace platform {

constexpr int kSimdWidth = 16;
constexpr const char* kSimdName = "avx512";

struct vmask {
    __mmask16 m;

    uint32_t bits() const { return m; }
    static vmask fromBits(uint32_t bits) { return {static_cast<__mmask16>(bits)}; }
};

inline vmask operator&(vmask a, vmask b) { return {static_cast<__mmask16>(a.m & b.m)}; }
inline vmask operator|(vmask a, vmask b) { return {static_cast<__mmask16>(a.m | b.m)}; }
inline vmask operator!(vmask a) { return {static_cast<__mmask16>(~a.m)}; }

struct vfloat {
    __m512 v;

    vfloat() = default;
    vfloat(__m512 x) : v(x) {}
    vfloat(float x) : v(_mm512_set1_ps(x)) {}  // broadcast
    static vfloat load(const float* p) { return _mm512_load_ps(p); }
    static vfloat loadBytes(const uint8_t* p) {
        return _mm512_cvtepi32_ps(_mm512_cvtepu8_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))));
    }
    void store(float* p) const { _mm512_store_ps(p, v); }
};

inline vfloat operator+(vfloat a, vfloat b) { return _mm512_add_ps(a.v, b.v); }
inline vfloat operator-(vfloat a, vfloat b) { return _mm512_sub_ps(a.v, b.v); }
inline vfloat operator*(vfloat a, vfloat b) { return _mm512_mul_ps(a.v, b.v); }
inline vfloat operator/(vfloat a, vfloat b) { return _mm512_div_ps(a.v, b.v); }
// vminps/vmaxps return the second operand unless the first compares below/above it.
inline vfloat min(vfloat a, vfloat b) { return _mm512_min_ps(a.v, b.v); }
inline vfloat max(vfloat a, vfloat b) { return _mm512_max_ps(a.v, b.v); }

inline vmask operator<(vfloat a, vfloat b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ)}; }
inline vmask operator<=(vfloat a, vfloat b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LE_OQ)}; }
inline vmask operator>(vfloat a, vfloat b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GT_OQ)}; }
inline vmask operator>=(vfloat a, vfloat b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ)}; }
inline vmask operator==(vfloat a, vfloat b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_EQ_OQ)}; }

inline vfloat select(vmask m, vfloat a, vfloat b) { return _mm512_mask_blend_ps(m.m, b.v, a.v); }
inline float reduceMin(vfloat a) { return _mm512_reduce_min_ps(a.v); }
inline float reduceMax(vfloat a) { return _mm512_reduce_max_ps(a.v); }

}  // namespace platform
