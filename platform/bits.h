// Bit tricks that some targets do in an instruction of their own.
#pragma once
#include <cstdint>

#if defined(__GFNI__) && !defined(RT_SIMD_SCALAR)
#include <immintrin.h>
#endif

namespace platform {

// x with its 32 bits in reverse order; usable in constant expressions. At run time,
// where the target has GFNI, one GF(2) affine map (the matrix 0x8040201008040201
// mirrors each byte's bits) and a byte swap, instead of three rounds of masks and
// shifts: the same result.
constexpr uint32_t reverseBits(uint32_t x) {
#if defined(__GFNI__) && !defined(RT_SIMD_SCALAR)
    if (!__builtin_is_constant_evaluated()) {
        const __m128i mirrored = _mm_gf2p8affine_epi64_epi8(_mm_cvtsi32_si128(int(x)),
                                                            _mm_set1_epi64x(0x8040201008040201ll), 0);
        return __builtin_bswap32(uint32_t(_mm_cvtsi128_si32(mirrored)));
    }
#endif
    x = ((x & 0xaaaaaaaau) >> 1) | ((x & 0x55555555u) << 1);
    x = ((x & 0xccccccccu) >> 2) | ((x & 0x33333333u) << 2);
    x = ((x & 0xf0f0f0f0u) >> 4) | ((x & 0x0f0f0f0fu) << 4);
    return __builtin_bswap32(x);
}

}  // namespace platform
