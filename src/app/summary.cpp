#include "app/summary.h"

#include <cstdio>

namespace rt {

namespace {

double perSecond(uint64_t n, double seconds) { return seconds > 0.0 ? double(n) / seconds : 0.0; }

}  // namespace

std::string jsonString(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

std::string summaryLine(const RunFacts& f) {
    const RenderStats& r = f.render;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%dx%d, %d spp, %.2f s, %.3f Mpaths/s, %.3f Mrays/s, %d threads (%s), SIMD %s, "
                  "NaN/Inf dropped %llu, saturated %llu",
                  r.width, r.height, r.spp, r.seconds, perSecond(r.paths, r.seconds) * 1e-6,
                  perSecond(r.rays, r.seconds) * 1e-6, r.threads, f.threadBackend.c_str(), f.simd.c_str(),
                  static_cast<unsigned long long>(r.dropped), static_cast<unsigned long long>(r.saturated));
    std::string line = buf;
    if (r.lengthCapped)
        line += ", paths cut by the length cap " + std::to_string(r.lengthCapped);
    return line;
}

std::string summaryJson(const RunFacts& f) {
    const RenderStats& r = f.render;
    char buf[2048];
    std::snprintf(
        buf, sizeof buf,
        "{\n"
        "  \"scene\": %s,\n  \"integrator\": %s,\n  \"width\": %d,\n  \"height\": %d,\n  \"spp\": %d,\n"
        "  \"seed\": %llu,\n  \"sampler\": %s,\n  \"seconds\": %.6f,\n  \"paths\": %llu,\n  \"rays\": %llu,\n"
        "  \"paths_per_second\": %.1f,\n  \"rays_per_second\": %.1f,\n  \"threads\": %d,\n"
        "  \"thread_backend\": %s,\n  \"simd\": %s,\n  \"nonfinite_dropped\": %llu,\n"
        "  \"saturated\": %llu,\n  \"length_capped\": %llu,\n  \"triangles\": %zu,\n  \"spheres\": %zu,\n"
        "  \"lights\": %zu,\n  \"degenerate_skipped\": %zu,\n"
        "  \"bvh\": {\"nodes\": %zu, \"leaves\": %zu, \"depth\": %d, \"sah_cost\": %.4f, "
        "\"build_seconds\": %.6f, \"bytes\": %zu}\n"
        "}\n",
        jsonString(f.scene).c_str(), jsonString(f.integrator).c_str(), r.width, r.height, r.spp,
        static_cast<unsigned long long>(f.seed), jsonString(f.sampler).c_str(), r.seconds,
        static_cast<unsigned long long>(r.paths), static_cast<unsigned long long>(r.rays), perSecond(r.paths, r.seconds), perSecond(r.rays, r.seconds),
        r.threads, jsonString(f.threadBackend).c_str(), jsonString(f.simd).c_str(),
        static_cast<unsigned long long>(r.dropped), static_cast<unsigned long long>(r.saturated),
        static_cast<unsigned long long>(r.lengthCapped), f.triangles, f.spheres, f.lights, f.degenerateSkipped,
        f.accel.nodes, f.accel.leaves, f.accel.depth, f.accel.sahCost, f.accel.buildSeconds, f.accel.bytes);
    return buf;
}

}  // namespace rt
