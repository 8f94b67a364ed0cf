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

namespace {

// The features, the kernel, what is left out and the memory, as JSON members.
std::string featuresJson(const RunFacts& f) {
    std::string omitted;
    for (const Omission& o : f.omitted)
        omitted += std::string(omitted.empty() ? "" : ",\n") + "    {\"what\": " + jsonString(o.what) +
                   ", \"why\": " + jsonString(o.why) + "}";
    char buf[1024];
    const SceneBytes& b = f.sceneBytes;
    std::snprintf(buf, sizeof buf,
                  "  \"features\": {\"bsdfs\": %s, \"lights\": %s, \"light_selection\": %s, \"light_tree_nodes\": %zu, "
                  "\"smooth_normals\": %s, \"thin_lens\": %s, \"instances\": %zu, \"instanced_triangles\": %zu, "
                  "\"instances_flattened\": %zu},\n"
                  "  \"kernel\": %s,\n"
                  "  \"memory\": {\"peak_resident_bytes\": %zu, \"geometry\": %zu, \"normals\": %zu, \"textures\": %zu, "
                  "\"materials\": %zu, \"environment\": %zu, \"bvh\": %zu, \"light_tables\": %zu, \"film\": %zu},\n",
                  jsonString(bsdfKindsText(f.features)).c_str(), jsonString(lightKindsText(f.features)).c_str(),
                  jsonString(f.features.lightSelection).c_str(), f.features.lightTreeNodes, f.features.smoothNormals ? "true" : "false", f.features.thinLens ? "true" : "false",
                  f.features.instances, f.features.instancedTriangles, f.features.instancesFlattened,
                  f.kernel.empty() ? "null" : jsonString(f.kernel).c_str(), f.peakResidentBytes, b.geometry,
                  b.normals, b.textures, b.materials, b.environment, f.accel.bytes, f.lightTableBytes, f.filmBytes);
    return buf + ("  \"left_out\": [\n" + omitted + "\n  ]\n");
}

}  // namespace

std::string sppText(const RenderStats& r) {
    std::string spp = std::to_string(r.spp) + " spp";
    if (r.partialSpp) spp += " (" + std::to_string(r.partialSpp) + " in part of the image: stopped early)";
    return spp;
}

std::string summaryLine(const RunFacts& f) {
    const RenderStats& r = f.render;
    const std::string spp = sppText(r);
    char buf[640];
    std::snprintf(buf, sizeof buf,
                  "%dx%d, %s, %.2f s, %.3f Mpaths/s, %.3f Mrays/s, %d threads (%s), SIMD %s, "
                  "NaN/Inf dropped %llu, saturated %llu",
                  r.width, r.height, spp.c_str(), r.seconds, perSecond(r.paths, r.seconds) * 1e-6,
                  perSecond(r.rays, r.seconds) * 1e-6, r.threads, f.threadBackend.c_str(), f.simd.c_str(),
                  static_cast<unsigned long long>(r.dropped), static_cast<unsigned long long>(r.saturated));
    std::string line = buf;
    if (r.streamed) line += ", film streamed";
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
        "  \"seed\": %llu,\n  \"sampler\": %s,\n  \"edge_samples\": %d,\n  \"film_checksum\": \"%016llx\",\n"
        "  \"seconds\": %.6f,\n  \"paths\": %llu,\n  \"rays\": %llu,\n"
        "  \"paths_per_second\": %.1f,\n  \"rays_per_second\": %.1f,\n  \"threads\": %d,\n"
        "  \"thread_backend\": %s,\n  \"simd\": %s,\n  \"nonfinite_dropped\": %llu,\n"
        "  \"saturated\": %llu,\n  \"length_capped\": %llu,\n  \"triangles\": %zu,\n  \"spheres\": %zu,\n"
        "  \"lights\": %zu,\n  \"degenerate_skipped\": %zu,\n"
        "  \"bvh\": {\"nodes\": %zu, \"leaves\": %zu, \"depth\": %d, \"sah_cost\": %.4f, "
        "\"build_seconds\": %.6f, \"bytes\": %zu},\n",
        jsonString(f.scene).c_str(), jsonString(f.integrator).c_str(), r.width, r.height, r.spp,
        static_cast<unsigned long long>(f.seed), jsonString(f.sampler).c_str(), f.edgeSamples,
        static_cast<unsigned long long>(f.filmChecksum), r.seconds,
        static_cast<unsigned long long>(r.paths), static_cast<unsigned long long>(r.rays), perSecond(r.paths, r.seconds), perSecond(r.rays, r.seconds),
        r.threads, jsonString(f.threadBackend).c_str(), jsonString(f.simd).c_str(),
        static_cast<unsigned long long>(r.dropped), static_cast<unsigned long long>(r.saturated),
        static_cast<unsigned long long>(r.lengthCapped), f.triangles, f.spheres, f.lights, f.degenerateSkipped,
        f.accel.nodes, f.accel.leaves, f.accel.depth, f.accel.sahCost, f.accel.buildSeconds, f.accel.bytes);
    const std::string film = "  \"partial_spp\": " + std::to_string(r.partialSpp) + ",\n  \"film_storage\": " +
                             jsonString(f.filmPlan.streamed ? "streamed" : "whole") +
                             ", \"film_storage_why\": " + jsonString(f.filmPlan.why) + ",\n";
    char startup[256];
    std::snprintf(startup, sizeof startup,
                  "  \"startup_seconds\": {\"load\": %.6f, \"bvh\": %.6f, \"lights\": %.6f, \"total\": %.6f},\n",
                  f.startup.load, f.startup.accel, f.startup.lights, f.startup.total);
    return buf + film + startup + featuresJson(f) + "}\n";
}

std::string explainText(const Features& features, const std::string& integrator, const std::string& kernel,
                        const std::vector<Omission>& omitted) {
    const Features& f = features;
    std::string text = "scene: " + std::to_string(f.triangles) + " triangles, " + std::to_string(f.spheres) +
                       " spheres; BSDFs: " + bsdfKindsText(f) + "; lights (" + std::to_string(f.lightCount) +
                       "): " + lightKindsText(f) + "; shading: " + (f.smoothNormals ? "smooth" : "flat") +
                       "; camera: " + (f.thinLens ? "thin lens" : "pinhole") + "\n";
    if (f.instances || f.instancesFlattened)
        text += "instances: " + std::to_string(f.instances) + " placing " + std::to_string(f.instancedTriangles) +
                " triangles (two-level BVH, each mesh stored once); " + std::to_string(f.instancesFlattened) +
                " emitting instances flattened into the scene's triangles, so the light set sees them\n";
    text += std::string("light selection: ") + f.lightSelection +
            (f.lightTreeNodes ? " (light tree of " + std::to_string(f.lightTreeNodes) + " nodes)" : std::string()) + "\n";
    text += "integrator: " + integrator + ", kernel: " + (kernel.empty() ? "its only one" : kernel) + "\n";
    text += "left out:\n";
    for (const Omission& o : omitted) text += "  " + o.what + ": " + o.why + "\n";
    return text;
}

}  // namespace rt
