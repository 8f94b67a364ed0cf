// Eight lanes of AVX2; masks are lanes of all ones or all zeros. Included through
// platform/simd.h only; semantics there.
#pragma once
#include <immintrin.h>

#include <cstdint>
#include <cstring>

namespace platform {

constexpr int kSimdWidth = 8;
constexpr const char* kSimdName = "avx2";

struct vmask {
    __m256 m;

    uint32_t bits() const { return static_cast<uint32_t>(_mm256_movemask_ps(m)); }
    static vmask fromBits(uint32_t bits) {
        const __m256i laneBits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        const __m256i set = _mm256_and_si256(_mm256_set1_epi32(static_cast<int>(bits)), laneBits);
        return {_mm256_castsi256_ps(_mm256_cmpeq_epi32(set, laneBits))};
    }
};

inline vmask operator&(vmask a, vmask b) { return {_mm256_and_ps(a.m, b.m)}; }
inline vmask operator|(vmask a, vmask b) { return {_mm256_or_ps(a.m, b.m)}; }
inline vmask operator!(vmask a) { return {_mm256_xor_ps(a.m, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))}; }

struct vfloat {
    __m256 v;

    vfloat() = default;
    vfloat(__m256 x) : v(x) {}
    vfloat(float x) : v(_mm256_set1_ps(x)) {}  // broadcast
    static vfloat load(const float* p) { return _mm256_load_ps(p); }
    static vfloat loadBytes(const uint8_t* p) {
        int64_t bytes;
        std::memcpy(&bytes, p, sizeof(bytes));
        return _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_cvtsi64_si128(bytes)));
    }
    void store(float* p) const { _mm256_store_ps(p, v); }
};

inline vfloat operator+(vfloat a, vfloat b) { return _mm256_add_ps(a.v, b.v); }
inline vfloat operator-(vfloat a, vfloat b) { return _mm256_sub_ps(a.v, b.v); }
inline vfloat operator*(vfloat a, vfloat b) { return _mm256_mul_ps(a.v, b.v); }
inline vfloat operator/(vfloat a, vfloat b) { return _mm256_div_ps(a.v, b.v); }
// vminps/vmaxps return the second operand unless the first compares below/above it.
inline vfloat min(vfloat a, vfloat b) { return _mm256_min_ps(a.v, b.v); }
inline vfloat max(vfloat a, vfloat b) { return _mm256_max_ps(a.v, b.v); }

inline vmask operator<(vfloat a, vfloat b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
inline vmask operator<=(vfloat a, vfloat b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
inline vmask operator>(vfloat a, vfloat b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
inline vmask operator>=(vfloat a, vfloat b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
inline vmask operator==(vfloat a, vfloat b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)}; }

inline vfloat select(vmask m, vfloat a, vfloat b) { return _mm256_blendv_ps(b.v, a.v, m.m); }

inline float reduceMin(vfloat a) {
    __m128 m = _mm_min_ps(_mm256_castps256_ps128(a.v), _mm256_extractf128_ps(a.v, 1));
    m = _mm_min_ps(m, _mm_movehl_ps(m, m));
    return _mm_cvtss_f32(_mm_min_ss(m, _mm_movehdup_ps(m)));
}
inline float reduceMax(vfloat a) {
    __m128 m = _mm_max_ps(_mm256_castps256_ps128(a.v), _mm256_extractf128_ps(a.v, 1));
    m = _mm_max_ps(m, _mm_movehl_ps(m, m));
    return _mm_cvtss_f32(_mm_max_ss(m, _mm_movehdup_ps(m)));
}

}  // namespace platform
