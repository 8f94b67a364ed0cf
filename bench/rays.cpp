// Ray-kernel throughput per BVH layout, side by side in one process (the machine is
// shared and noisy: compare the ratios): camera rays (single and 4x4 packets),
// diffuse bounce rays from the camera hits (cosine-distributed, single), and shadow
// rays from the camera hits toward one point (single and packets), on 1 thread and
// on all; build time (on 1 thread and on all: the same tree) and bytes per triangle.
// Built as build/bench/rays-embree (make bench-embree, -DRT_WITH_EMBREE), it traces the
// same rays with Embree 3 (bench/embree_accel.h) and adds its figures and the ratios
// float / embree to every row. Scenes: the Cornell box, the Stanford
// bunny (../shared/meshes/bunny.obj, skipped with a message when absent) and the
// bunny after two levels of 4:1 midpoint subdivision (1.2M triangles; a fixed-seed
// soup of 1M small triangles without the bunny). Every layout's answers are checked
// against the binary BVH's, t bit for bit: a mismatch exits with status 1.
// Rays are made once per scene and every pass traces the same ones after a warm-up
// pass, kRepeats passes per layout, layouts taking turns. A pass is cut into tasks
// of 512 rays (about 0.1 ms) handed to the threads; each task keeps its fastest time
// over the passes, and a figure is the sum of those over the thread count. On a
// machine shared with other jobs a task that was descheduled, or slowed by another
// job in the cache, is thus measured again: the figures and ratios are those of
// threads that have their cores (src/perf/ray_workload.h, shared with render --bench).
// The last column, load, is the binary layout's best wall-clock pass over that figure:
// 1 on an idle machine, more under load.
//   build/bench/rays [SIZE [SCENE]]   camera rays: SIZE x SIZE pixels (default 512);
//                                     SCENE: cornell, bunny, bunny-x16 or soup only,
//                                     or a .scene or .obj file (instanced scenes: no Embree)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "accel/accel.h"
#include "perf/ray_workload.h"
#include "perf/triangle_soup.h"
#include "platform/cpu.h"
#include "platform/threads.h"
#include "scene/builtin.h"
#include "scene/load.h"
#include "scene/obj_loader.h"
#ifdef RT_WITH_EMBREE
#include "bench/embree_accel.h"
#endif

namespace {

using namespace rt;
using namespace rt::perf;

constexpr int kRepeats = 5;

// The flat 4:1 split of every triangle at its edge midpoints (shared, so the mesh
// stays closed): the same surface with four times the triangles.
void subdivide(Scene& scene) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
    auto midpoint = [&](uint32_t a, uint32_t b) {
        const auto [it, inserted] = midpoints.try_emplace(std::minmax(a, b), static_cast<uint32_t>(scene.positions.size()));
        if (inserted) scene.positions.push_back(0.5f * (scene.positions[a] + scene.positions[b]));
        return it->second;
    };
    std::vector<Triangle> coarse;
    coarse.swap(scene.triangles);
    scene.triangleNormals.clear();  // the new vertices have no normals: every fine triangle is flat
    for (const Triangle& tri : coarse) {
        const auto [a, b, c] = tri.v;
        const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        for (const std::array<uint32_t, 3>& v : {std::array<uint32_t, 3>{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}}) {
            Triangle fine = tri;
            fine.v = v;
            scene.addTriangle(fine);
        }
    }
}

// Rays on which Embree's answer differs from ours beyond rounding: hit against miss
// (or occluded against not), or t more than 1e-4 relative apart. Its triangle test is
// not ours, so rays through shared edges may legitimately differ; printed, not failed.
size_t disagreements(const RaySet& set, const RayAnswers& got, const RayAnswers& reference) {
    size_t differ = 0;
    for (size_t i = 0; i < set.rays.size(); ++i) {
        if (!set.used(i)) continue;
        const float a = got.t[i], b = reference.t[i];
        differ += std::isinf(a) != std::isinf(b) || std::fabs(a - b) > 1e-4f * std::fabs(b);
    }
    return differ;
}

// The layouts (and Embree, in rays-embree) built on `threads` threads.
std::vector<std::unique_ptr<Accel>> buildAll(const Scene& scene, int threads) {
    platform::setThreadCount(threads);
    std::vector<std::unique_ptr<Accel>> accels;
    for (AccelLayout layout : kAccelLayouts) accels.push_back(buildAccel(scene, layout));
#ifdef RT_WITH_EMBREE
    if (scene.instances.empty())  // bench/embree_accel.h knows the scene's own triangles only
        accels.push_back(std::make_unique<bench::EmbreeAccel>(scene, threads));
#endif
    return accels;
}

bool benchScene(const std::string& name, const Scene& scene, int size) {
    const size_t triangles = scene.triangles.size() + instancedTriangleCount(scene);
    const int allThreads = platform::hardwareThreads();
    std::printf("\n### %s: %zu triangles, %zu spheres", name.c_str(), triangles, scene.spheres.size());
    if (!scene.instances.empty())
        std::printf(" (%zu instances, two-level BVH)", scene.instances.size());
    std::printf("\n\n");
    // Built on 1 thread, then on all (the trees must be the same); the latter are traced.
    const std::vector<std::unique_ptr<Accel>> serial = buildAll(scene, 1);
    const std::vector<std::unique_ptr<Accel>> accels = buildAll(scene, allThreads);
    const size_t ours = std::size(kAccelLayouts);  // accels[ours], if there, is Embree
    const bool withEmbree = accels.size() > ours;
    std::printf("| layout | children | build s, 1 thread | build s, %d threads | bytes/tri | nodes | leaves | depth | "
                "SAH cost |\n|---|---|---|---|---|---|---|---|---|\n",
                allThreads);
    bool ok = true;
    const auto bytesPerTriangle = [&](const AccelStats& s) {
        return double(s.bytes) / double(std::max<size_t>(1, triangles + scene.spheres.size()));
    };
    for (size_t a = 0; a < accels.size(); ++a) {
        const AccelStats s = accels[a]->stats(), one = serial[a]->stats();
        std::printf("| %s | %d | %.3f | %.3f | %.1f | %zu | %zu | %d | %.2f |\n", s.layout, s.width, one.buildSeconds,
                    s.buildSeconds, bytesPerTriangle(s), s.nodes, s.leaves, s.depth, s.sahCost);
        if (a < ours && (s.nodes != one.nodes || s.leaves != one.leaves || s.sahCost != one.sahCost)) {
            std::printf("MISMATCH: %s: the tree built on %d threads differs from the one built on 1\n", s.layout,
                        allThreads);
            ok = false;
        }
    }
#ifdef RT_WITH_EMBREE
    std::printf("\n%s\n", static_cast<const bench::EmbreeAccel&>(*accels[ours]).describe().c_str());
#endif
    if (withEmbree) {
        const AccelStats f = accels[1]->stats(), e = accels[ours]->stats();
        std::printf("\nfloat / embree: build time %.2f (on 1 thread %.2f), bytes per triangle %.2f (Embree's "
                    "width and SAH cost are not exposed)\n",
                    f.buildSeconds / e.buildSeconds, serial[1]->stats().buildSeconds / serial[ours]->stats().buildSeconds,
                    bytesPerTriangle(f) / bytesPerTriangle(e));
    }
    const RayWorkload w = makeRayWorkload(scene, *accels[0], size);
    std::printf("\n%zu camera rays, %zu diffuse and %zu shadow rays (the camera hits)\n\n", w.camera.count,
                w.diffuse.count, w.shadow.count);
    std::printf("| threads | rays | Mrays/s binary | float | quantized | float / binary | quantized / binary | load |%s\n",
                withEmbree ? " embree | float / embree | disagree |" : "");
    std::printf("|---|---|---|---|---|---|---|---|%s\n", withEmbree ? "---|---|---|" : "");
    std::vector<int> threadCounts{1};
    if (allThreads > 1) threadCounts.push_back(allThreads);
    for (int threads : threadCounts) {
        platform::setThreadCount(threads);
        for (int kind = 0; kind < kRayKindCount; ++kind) {
            const RayKind k = static_cast<RayKind>(kind);
            const RaySet& set = raysOf(w, k);
            std::vector<PassTimes> best(accels.size());
            std::vector<RayAnswers> answers(accels.size());
            for (size_t a = 0; a < accels.size(); ++a) {
                PassTimes warmUp;
                tracePass(*accels[a], w, k, answers[a], warmUp);
            }
            for (int repeat = 0; repeat < kRepeats; ++repeat) {
                for (size_t a = 0; a < accels.size(); ++a) tracePass(*accels[a], w, k, answers[a], best[a]);
            }
            // Every layout and kernel against the binary layout's single rays.
            RayAnswers reference;
            PassTimes unused;
            tracePass(*accels[0], w, k == kCameraPacket ? kCameraSingle : k == kShadowPacket ? kShadowSingle : k,
                      reference, unused);
            for (size_t a = 0; a < ours; ++a) {
                const size_t wrong = mismatches(set, answers[a], reference);
                if (wrong > 0) {
                    std::printf("MISMATCH: %s, %s: %zu rays differ from the binary BVH's single rays\n",
                                accels[a]->stats().layout, kRayKindNames[k], wrong);
                    ok = false;
                }
            }
            const auto mrays = [&](size_t a) { return double(set.count) / best[a].seconds() * 1e-6; };
            std::printf("| %d | %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f |", threads, kRayKindNames[k], mrays(0),
                        mrays(1), mrays(2), best[0].seconds() / best[1].seconds(), best[0].seconds() / best[2].seconds(),
                        best[0].wall / best[0].seconds());
            if (withEmbree) {
                std::printf(" %.2f | %.2f | %zu |", mrays(ours), best[ours].seconds() / best[1].seconds(),
                            disagreements(set, answers[ours], reference));
            }
            std::printf("\n");
            std::fflush(stdout);
        }
    }
    return ok;
}

}  // namespace

int main(int argc, char** argv) {
    const int size = argc > 1 ? std::atoi(argv[1]) : 512;
    const std::string only = argc > 2 ? argv[2] : "";
    if (size < 4 || argc > 3) {
        std::fprintf(stderr, "usage: rays [SIZE >= 4 [cornell|bunny|bunny-x16|soup|FILE.scene|FILE.obj]]\n");
        return 2;
    }
    if (std::filesystem::path(only).has_extension()) {  // a scene file: that alone
        std::vector<std::string> warnings;
        const Scene scene = loadScene(only, warnings);
        return benchScene(scene.name, scene, size) ? 0 : 1;
    }
    const auto wanted = [&](const char* name) { return only.empty() || only == name; };
    std::printf("## bench/rays: %s, SIMD %s (%d lanes), %d hardware threads (%s), %dx%d camera rays\n",
                platform::cpuName().c_str(), platform::simdLevel().c_str(), platform::simdWidthFloats(),
                platform::hardwareThreads(), platform::threadBackendName(), size, size);
    bool ok = true;
    if (wanted("cornell")) {
        Scene cornell;
        makeBuiltinScene("cornell", cornell);
        ok = benchScene("cornell", cornell, size) && ok;
    }

    const std::string bunnyPath = "../shared/meshes/bunny.obj";
    Scene bunny;
    const bool haveBunny = std::filesystem::exists(bunnyPath);
    if (haveBunny && (wanted("bunny") || wanted("bunny-x16"))) {
        std::vector<std::string> warnings;
        loadObj(bunnyPath, bunny, warnings);
        frameCamera(bunny);
        if (wanted("bunny")) ok = benchScene("bunny", bunny, size) && ok;
        if (wanted("bunny-x16")) {
            // Two levels of 4:1 subdivision: the same surface in 16 times the triangles.
            subdivide(bunny);
            subdivide(bunny);
            ok = benchScene("bunny-x16", bunny, size) && ok;
        }
    }
    if (!haveBunny) {
        std::printf("\n%s not found (run from the repository root): bunny skipped, the 1M mesh is a soup\n",
                    bunnyPath.c_str());
    }
    if ((!haveBunny && only.empty()) || only == "soup") {
        Scene soup = triangleSoup(1000000, 1);
        frameCamera(soup);
        ok = benchScene("soup", soup, size) && ok;
    }
    return ok ? 0 : 1;
}
