#include "platform/cpu.h"
#include "platform/simd.h"

#if defined(__linux__)
#include <unistd.h>

#include <fstream>
#include <sstream>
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

MachineCpuTime machineCpuTime() {
    MachineCpuTime t;
#if defined(__linux__)
    std::ifstream in("/proc/stat");
    const long ticksPerSecond = sysconf(_SC_CLK_TCK);
    for (std::string line; std::getline(in, line) && line.compare(0, 3, "cpu") == 0;) {
        if (line.size() > 3 && line[3] >= '0' && line[3] <= '9') {
            ++t.cpus;
            continue;
        }
        // cpu user nice system idle iowait irq softirq steal: all but idle and iowait.
        std::istringstream fields(line.substr(3));
        double ticks[8] = {};
        for (double& v : ticks) fields >> v;
        if (!fields || ticksPerSecond <= 0) return {};
        t.busySeconds = (ticks[0] + ticks[1] + ticks[2] + ticks[5] + ticks[6] + ticks[7]) / double(ticksPerSecond);
    }
#endif
    return t;
}

}  // namespace platform
