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

// The busy processor time of the whole machine so far, every program's, summed over its
// processors (a virtual machine's stolen time counts as busy), and how many processors
// that is. Linux: /proc/stat; cpus is 0 where unknown.
struct MachineCpuTime {
    double busySeconds = 0.0;
    int cpus = 0;
};
MachineCpuTime machineCpuTime();

}  // namespace platform
