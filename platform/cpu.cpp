#include "platform/cpu.h"
#include "platform/simd.h"

#if defined(__linux__)
#include <fstream>
#endif

namespace platform {

// The lane type simd.h picked, so the report is the kernels' width: on armv7, NEON
// without AArch64 builds the scalar lanes (simd.h's NEON lanes are AArch64 only).
std::string simdLevel() { return kSimdName; }

int simdWidthFloats() { return kSimdWidth; }

std::string cpuName() {
#if defined(__linux__)
    std::ifstream in("/proc/cpuinfo");
    const std::string key = "model name";
    for (std::string line; std::getline(in, line);) {
        if (line.compare(0, key.size(), key) != 0) continue;
        const size_t colon = line.find(':');
        const size_t start = line.find_first_not_of(" \t", colon == std::string::npos ? line.size() : colon + 1);
        if (start != std::string::npos) return line.substr(start, line.find_last_not_of(" \t") + 1 - start);
    }
#endif
    return "unknown";
}

}  // namespace platform
