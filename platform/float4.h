// Four floats (or ints) as one vector where the target has 4-lane registers (SSE, NEON),
// through the compiler's vector extensions (GCC and Clang), and as plain code where it
// has none: for small fixed-size work such as boxes, where vfloat's width
// (platform/simd.h) would not fit. min4 and max4 have vfloat's min and max semantics
// (a < b ? a : b); truncate4 is static_cast<int> per lane (values must fit an int).
#pragma once
#include <cstdint>

namespace platform {

typedef float float4 __attribute__((vector_size(16)));
typedef int32_t int4 __attribute__((vector_size(16)));

inline float4 min4(float4 a, float4 b) { return a < b ? a : b; }
inline float4 max4(float4 a, float4 b) { return a > b ? a : b; }
inline int4 min4(int4 a, int4 b) { return a < b ? a : b; }
inline int4 truncate4(float4 v) { return __builtin_convertvector(v, int4); }

}  // namespace platform
