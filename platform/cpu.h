// What CPU we run on and which SIMD level this build was compiled for.
#pragma once
#include <string>

namespace platform {

// Compile-time SIMD level of this build: "avx512", "avx2", "sse4", "neon" or "scalar"
// (RT_SIMD_SCALAR forces "scalar" whatever the compiler flags allow).
std::string simdLevel();

// Floats per SIMD register at that level: 16, 8, 4, 4 or 1.
int simdWidthFloats();

// The "model name" of /proc/cpuinfo on Linux; "unknown" where there is none.
std::string cpuName();

}  // namespace platform
