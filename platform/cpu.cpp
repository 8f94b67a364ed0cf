#include "platform/cpu.h"

#if defined(__linux__)
#include <fstream>
#endif

namespace platform {

namespace {

// One table so the name and the width can never disagree.
struct SimdLevel {
    const char* name;
    int widthFloats;
};

constexpr SimdLevel kBuildLevel =
#if defined(RT_SIMD_SCALAR)
    {"scalar", 1};
#elif defined(__AVX512F__)
    {"avx512", 16};
#elif defined(__AVX2__)
    {"avx2", 8};
#elif defined(__SSE4_2__) || defined(__SSE4_1__)
    {"sse4", 4};
#elif defined(__ARM_NEON)
    {"neon", 4};
#else
    {"scalar", 1};
#endif

}  // namespace

std::string simdLevel() { return kBuildLevel.name; }

int simdWidthFloats() { return kBuildLevel.widthFloats; }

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
