// The fixed workload of `render --bench`: ray-kernel throughput on two scenes and
// whole-renderer paths per second on built-in scenes, each at 1 thread and at all
// threads, with checksums of the exact results. The CLI (src/app/bench_command.cpp)
// prints and saves what these return; the tests run the same cases at a tiny scale.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/sampler.h"
#include "perf/ray_workload.h"
#include "render/renderer.h"

namespace rt::perf {

// --- ray kernels ------------------------------------------------------------------

struct RayCase {
    std::string scene;  // "cornell" (built-in) or "soup" (perf::triangleSoup, kSoupTriangles)
    int size = 0;       // size x size camera rays
};

constexpr int kSoupTriangles = 100000;
constexpr uint64_t kSoupSeed = 1;

// The scene of a RayCase, camera included.
Scene rayCaseScene(const std::string& name);

struct RayKindResult {
    size_t rays = 0;               // active rays of one pass
    std::vector<double> seconds;   // per thread count: PassTimes::seconds() over the passes
    std::vector<double> load;      // per thread count: the fastest wall-clock pass / seconds
    std::vector<std::vector<double>> passSeconds;  // per thread count: PassTimes::passes, one per timed pass
    uint64_t checksum = 0;         // answersChecksum of the first pass
    size_t mismatches = 0;         // rays whose answer differed between passes, thread counts or kernels
};

struct RayCaseResult {
    RayCase spec;
    size_t triangles = 0, spheres = 0;
    std::string layout;
    double buildSeconds = 0.0;
    RayKindResult kinds[kRayKindCount];
    bool stopped = false;  // a stop signal cut it short; the figures are incomplete
};

// Per thread count in threadCounts and per kind: one warm-up pass, then `passes` timed
// ones. Every pass's answers must equal the first single-thread pass's, and the packet
// kernels' the single-ray ones' (counted in mismatches). Polls platform::stopRequested().
RayCaseResult runRayCase(const RayCase& spec, const std::vector<int>& threadCounts, int passes);

// --- whole renderer ---------------------------------------------------------------

// The same image as `render SCENE --integrator I --sampler S --seed N --width W
// --height W --spp P` (default options otherwise).
struct RenderCase {
    std::string scene;
    std::string integrator = "pt-mis";
    SamplerKind sampler = SamplerKind::Independent;
    uint64_t seed = 1;
    int size = 0;
    int spp = 0;
};

struct RenderRun {
    RenderStats stats;      // stats.stopped: a stop signal cut it short
    uint64_t checksum = 0;  // filmChecksum of the image
    // Processor time of the whole process over stats.seconds x threads: about 1 when the
    // render had its cores to itself, less on a machine loaded with other work.
    double cpuUse = 0.0;
    std::vector<double> passMpaths;  // per progressive pass: its paths / its seconds, in millions
};

RenderRun runRenderCase(const RenderCase& spec, int threads);

// --- the workload ----------------------------------------------------------------

struct Workload {
    std::vector<RayCase> rays;
    std::vector<RenderCase> renders;
    int rayPasses = 0;
};

// scale > 0 multiplies the ray count (camera rays: size * sqrt(scale), at least 16) and
// the samples per pixel (at least 1); scale 1 takes about 25 s on 2 idle cores
// (bench/README.md). The scenes, image sizes and seeds stay the same.
Workload benchWorkload(double scale);

}  // namespace rt::perf
