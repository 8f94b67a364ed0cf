// SIMD lanes: platform::vfloat holds kSimdWidth floats, platform::vmask one bool
// per lane. The width is fixed at build time from the compiler's target macros,
// in the same order as platform/cpu.h reports it:
//   RT_SIMD_SCALAR -> 1 (plain C++, whatever the target allows)
//   AVX-512F -> 16,  AVX2 -> 8,  SSE4.1 -> 4,  NEON (AArch64) -> 4,  otherwise 1.
// This header, the simd_*.h files it picks and bits.h are the only ones that include
// intrinsics headers; kernels are written once over vfloat and vmask.
//
// Every implementation gives these exact semantics (IEEE single precision, round
// to nearest; no fused multiply-add, so results are the same bit for bit on every
// width and in the scalar build):
//   vfloat(x)               broadcast
//   vfloat::load(p)         kSimdWidth floats from p, aligned to 4 * kSimdWidth bytes
//   vfloat::loadBytes(p)    kSimdWidth bytes from p (any alignment), each to a float 0..255
//   v.store(p)              kSimdWidth floats to p, aligned as for load
//   + - * /                 per lane, correctly rounded
//   min(a, b)               a < b ? a : b   (so a NaN in a gives b, a NaN in b gives b)
//   max(a, b)               a > b ? a : b   (likewise)
//   < <= > >= ==            ordered: false where either lane is NaN
//   select(m, a, b)         m ? a : b per lane
//   reduceMin, reduceMax    over all lanes (lanes must not be NaN)
//   vmask & | !             per lane
//   m.bits()                lane i -> bit i;  vmask::fromBits(b): the inverse
//   any(m), none(m)
#pragma once
#include <cstdint>

#if defined(RT_SIMD_SCALAR)
#include "platform/simd_scalar.h"
#elif defined(__AVX512F__)
#include "platform/simd_avx512.h"
#elif defined(__AVX2__)
#include "platform/simd_avx2.h"
#elif defined(__SSE4_1__)
#include "platform/simd_sse4.h"
#elif defined(__ARM_NEON) && defined(__aarch64__)
#include "platform/simd_neon.h"
#else
#include "platform/simd_scalar.h"
#endif

namespace platform {

static_assert(kSimdWidth == 1 || kSimdWidth == 4 || kSimdWidth == 8 || kSimdWidth == 16);
// Lane masks fit a uint32_t.
static_assert(kSimdWidth <= 32);

inline bool any(vmask m) { return m.bits() != 0; }
inline bool none(vmask m) { return m.bits() == 0; }

// Bit tricks on lane masks (compiler builtins, so they live here too).
// Index of the lowest set bit; bits must not be 0.
inline int lowestBit(uint32_t bits) { return __builtin_ctz(bits); }
inline int bitCount(uint32_t bits) { return __builtin_popcount(bits); }

}  // namespace platform
