// Ray-kernel throughput per BVH layout, side by side in one process (the machine is
// shared and noisy: compare the ratios): camera rays (single and 4x4 packets),
// diffuse bounce rays from the camera hits (cosine-distributed, single), and shadow
// rays from the camera hits toward one point (single and packets), on 1 thread and
// on all; build time and bytes per triangle. Scenes: the Cornell box, the Stanford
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
// threads that have their cores. The last column, load, is the binary layout's
// best wall-clock pass over that figure: 1 on an idle machine, more under load.
//   build/bench/rays [SIZE [SCENE]]   camera rays: SIZE x SIZE pixels (default 512);
//                                     SCENE: cornell, bunny, bunny-x16 or soup only
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "accel/aabb.h"
#include "accel/accel.h"
#include "core/frame.h"
#include "core/rng.h"
#include "core/spawn.h"
#include "core/warp.h"
#include "platform/cpu.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "render/camera.h"
#include "scene/builtin.h"
#include "scene/load.h"
#include "scene/obj_loader.h"
#include "scene/surface.h"

namespace {

using namespace rt;

constexpr int kRepeats = 5;
constexpr int kPacketsPerTask = 32;  // work unit of parallelFor: 512 rays

// Rays stored both ways: single-ray kernels read `rays`, packet kernels `packets`
// (lane i of packet p is rays[kPacketSize * p + i], active where `active` says).
struct RaySet {
    std::vector<Ray> rays;
    std::vector<RayPacket> packets;
    std::vector<PacketMask> active;
    size_t count = 0;  // active rays

    void add(int lane, const Ray& ray, bool use) {
        if (lane == 0) {
            packets.emplace_back();
            active.push_back(0);
        }
        rays.push_back(ray);
        packets.back().set(lane, ray);
        if (use) {
            active.back() |= 1u << lane;
            ++count;
        }
    }
    bool used(size_t i) const { return active[i / kPacketSize] >> (i % kPacketSize) & 1u; }
};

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
    for (const Triangle& tri : coarse) {
        const auto [a, b, c] = tri.v;
        const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        for (const std::array<uint32_t, 3>& v : {std::array<uint32_t, 3>{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}}) {
            Triangle fine = tri;
            fine.v = v;
            fine.n = {kNoNormal, kNoNormal, kNoNormal};
            scene.addTriangle(fine);
        }
    }
}

Scene triangleSoup(int count, uint64_t seed) {
    Scene scene;
    scene.materials.push_back(Material{"grey", Spectrum(0.5f)});
    Rng rng(seed, 0, 0);
    auto next3 = [&rng] {
        const float x = rng.next1D(), y = rng.next1D();
        return Vec3(x, y, rng.next1D());
    };
    while (scene.triangles.size() < static_cast<size_t>(count)) {
        const Vec3 center = next3();
        const uint32_t first = static_cast<uint32_t>(scene.positions.size());
        for (int i = 0; i < 3; ++i) scene.positions.push_back(center + 0.02f * (next3() - 0.5f));
        scene.addTriangle(Triangle{{first, first + 1, first + 2}});
    }
    return scene;
}

Aabb sceneBounds(const Scene& scene) {
    Aabb box;
    for (const Vec3& p : scene.positions) box.extend(p);
    for (const Sphere& s : scene.spheres) {
        box.extend(s.center - s.radius);
        box.extend(s.center + s.radius);
    }
    return box;
}

// The shadow rays' target: the centre of the emitters moved 1% of the way to the
// scene's centre (so it lies just off the light), or a point above the scene.
Vec3 lightPoint(const Scene& scene) {
    const Aabb box = sceneBounds(scene);
    Vec3 sum(0.0f);
    int emitters = 0;
    for (const Triangle& tri : scene.triangles) {
        if (!scene.materials[tri.material].emits()) continue;
        sum += (scene.positions[tri.v[0]] + scene.positions[tri.v[1]] + scene.positions[tri.v[2]]) / 3.0f;
        ++emitters;
    }
    if (emitters > 0) return glm::mix(sum / float(emitters), box.center(), 0.01f);
    return box.center() + maxComponent(box.hi - box.lo) * Vec3(0.5f, 2.0f, -1.0f);
}

struct Workload {
    RaySet camera, diffuse, shadow;
};

// Camera rays in 4x4 pixel blocks (one packet each); the bounce and shadow rays of
// each camera hit, found with the reference layout.
Workload makeWorkload(const Scene& scene, const Accel& reference, int size) {
    Camera cameraSettings = scene.camera;
    cameraSettings.width = cameraSettings.height = size;
    const CameraRays camera(cameraSettings);
    const Vec3 light = lightPoint(scene);
    Workload w;
    for (int by = 0; by < size; by += 4) {
        for (int bx = 0; bx < size; bx += 4) {
            for (int lane = 0; lane < kPacketSize; ++lane) {
                const int x = bx + lane % 4, y = by + lane / 4;
                const bool inside = x < size && y < size;
                const Ray ray = camera.generate(float(x) + 0.5f, float(y) + 0.5f, Vec2(0.5f));
                w.camera.add(lane, ray, inside);
                Hit hit;
                const bool found = inside && reference.intersect(ray, hit);
                Ray bounce = ray, shadow = ray;
                if (found) {
                    const SurfacePoint sp = surfaceAt(scene, ray, hit);
                    const Vec3 n = glm::dot(sp.ng, ray.dir) < 0.0f ? sp.ng : -sp.ng;
                    Rng rng(7, static_cast<uint64_t>(y) * size + x, 0);
                    const float u0 = rng.next1D();
                    const Vec3 dir = Frame(n).toWorld(sampleCosineHemisphere(Vec2(u0, rng.next1D())));
                    bounce = Ray{offsetRayOrigin(sp.p, sp.pError, sp.ng, dir), dir};
                    const Vec3 toLight = light - sp.p;
                    const Vec3 shadowDir = glm::normalize(toLight);
                    const Vec3 org = offsetRayOrigin(sp.p, sp.pError, sp.ng, shadowDir);
                    shadow = Ray{org, shadowDir, glm::length(light - org)};
                }
                w.diffuse.add(lane, bounce, found);
                w.shadow.add(lane, shadow, found);
            }
        }
    }
    return w;
}

enum Kind { kCameraSingle, kCameraPacket, kDiffuse, kShadowSingle, kShadowPacket, kKindCount };
const char* const kKindNames[kKindCount] = {"camera, single", "camera, packets", "diffuse, single",
                                            "shadow, single", "shadow, packets"};

// One pass over a ray set; the answers go to t (closest hit, or +-inf for a miss)
// and prim, one entry per ray (occlusion: t 1 or 0).
struct Answers {
    std::vector<float> t;
    std::vector<uint32_t> prim;
};

// Seconds: each task's fastest run, and the fastest whole pass.
struct PassTimes {
    std::vector<double> task;
    double wall = 1e30;

    // The time the pass takes when no task is slowed by anything outside it.
    double seconds() const {
        double sum = 0.0;
        for (double t : task) sum += t;
        return sum / platform::threadCount();
    }
};

void tracePass(const Accel& accel, const Workload& w, Kind kind, Answers& out, PassTimes& times) {
    const RaySet& set = kind <= kCameraPacket ? w.camera : kind == kDiffuse ? w.diffuse : w.shadow;
    out.t.assign(set.rays.size(), -kInfinity);
    out.prim.assign(set.rays.size(), kNoPrimitive);
    const int tasks = static_cast<int>((set.packets.size() + kPacketsPerTask - 1) / kPacketsPerTask);
    times.task.resize(tasks, 1e30);
    const platform::Timer timer;
    platform::parallelFor(tasks, [&](int task, int) {
        const platform::Timer taskTimer;
        const size_t begin = size_t(task) * kPacketsPerTask;
        const size_t end = std::min(set.packets.size(), begin + kPacketsPerTask);
        for (size_t p = begin; p < end; ++p) {
            const size_t first = p * kPacketSize;
            const PacketMask active = set.active[p];
            if (kind == kCameraPacket) {
                HitPacket hits;
                const PacketMask found = accel.intersectPacket(set.packets[p], active, hits);
                for (int lane = 0; lane < kPacketSize; ++lane) {
                    if (found >> lane & 1u) {
                        out.t[first + lane] = hits.t[lane];
                        out.prim[first + lane] = hits.prim[lane];
                    }
                }
            } else if (kind == kShadowPacket) {
                const PacketMask blocked = accel.occludedPacket(set.packets[p], active);
                for (int lane = 0; lane < kPacketSize; ++lane) out.t[first + lane] = float(blocked >> lane & 1u);
            } else {
                for (int lane = 0; lane < kPacketSize; ++lane) {
                    if (!(active >> lane & 1u)) continue;
                    const Ray& ray = set.rays[first + lane];
                    if (kind == kShadowSingle) {
                        out.t[first + lane] = float(accel.occluded(ray));
                    } else {
                        Hit hit;
                        if (accel.intersect(ray, hit)) {
                            out.t[first + lane] = hit.t;
                            out.prim[first + lane] = hit.prim;
                        }
                    }
                }
            }
        }
        times.task[task] = std::min(times.task[task], taskTimer.seconds());
    });
    times.wall = std::min(times.wall, timer.seconds());
}

// Rays whose answer differs from the reference: t (or occlusion) bit for bit. A
// different primitive at the same t is a tie (a shared edge), not an error.
size_t mismatches(const RaySet& set, const Answers& got, const Answers& reference) {
    size_t wrong = 0;
    for (size_t i = 0; i < set.rays.size(); ++i) {
        if (set.used(i)) wrong += std::memcmp(&got.t[i], &reference.t[i], sizeof(float)) != 0;
    }
    return wrong;
}

bool benchScene(const std::string& name, const Scene& scene, int size) {
    const size_t triangles = scene.triangles.size();
    std::printf("\n### %s: %zu triangles, %zu spheres\n\n", name.c_str(), triangles, scene.spheres.size());
    std::printf("| layout | children | build s | bytes/tri | nodes | leaves | depth | SAH cost |\n|---|---|---|---|---|---|---|---|\n");
    std::vector<std::unique_ptr<Accel>> accels;
    platform::setThreadCount(0);
    for (AccelLayout layout : kAccelLayouts) {
        accels.push_back(buildAccel(scene, layout));
        const AccelStats s = accels.back()->stats();
        std::printf("| %s | %d | %.3f | %.1f | %zu | %zu | %d | %.2f |\n", s.layout, s.width, s.buildSeconds,
                    double(s.bytes) / double(std::max<size_t>(1, triangles + scene.spheres.size())), s.nodes, s.leaves,
                    s.depth, s.sahCost);
    }
    const Workload w = makeWorkload(scene, *accels[0], size);
    std::printf("\n%zu camera rays, %zu diffuse and %zu shadow rays (the camera hits)\n\n", w.camera.count,
                w.diffuse.count, w.shadow.count);
    std::printf("| threads | rays | Mrays/s binary | float | quantized | float / binary | quantized / binary | load |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    bool ok = true;
    std::vector<int> threadCounts{1};
    if (platform::hardwareThreads() > 1) threadCounts.push_back(platform::hardwareThreads());
    for (int threads : threadCounts) {
        platform::setThreadCount(threads);
        for (int kind = 0; kind < kKindCount; ++kind) {
            const Kind k = static_cast<Kind>(kind);
            const RaySet& set = k <= kCameraPacket ? w.camera : k == kDiffuse ? w.diffuse : w.shadow;
            std::vector<PassTimes> best(accels.size());
            std::vector<Answers> answers(accels.size());
            for (size_t a = 0; a < accels.size(); ++a) {
                PassTimes warmUp;
                tracePass(*accels[a], w, k, answers[a], warmUp);
            }
            for (int repeat = 0; repeat < kRepeats; ++repeat) {
                for (size_t a = 0; a < accels.size(); ++a) tracePass(*accels[a], w, k, answers[a], best[a]);
            }
            // Every layout and kernel against the binary layout's single rays.
            Answers reference;
            PassTimes unused;
            tracePass(*accels[0], w, k == kCameraPacket ? kCameraSingle : k == kShadowPacket ? kShadowSingle : k,
                      reference, unused);
            for (size_t a = 0; a < accels.size(); ++a) {
                const size_t wrong = mismatches(set, answers[a], reference);
                if (wrong > 0) {
                    std::printf("MISMATCH: %s, %s: %zu rays differ from the binary BVH's single rays\n",
                                accels[a]->stats().layout, kKindNames[k], wrong);
                    ok = false;
                }
            }
            const auto mrays = [&](size_t a) { return double(set.count) / best[a].seconds() * 1e-6; };
            std::printf("| %d | %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f |\n", threads, kKindNames[k], mrays(0),
                        mrays(1), mrays(2), best[0].seconds() / best[1].seconds(), best[0].seconds() / best[2].seconds(),
                        best[0].wall / best[0].seconds());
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
        std::fprintf(stderr, "usage: rays [SIZE >= 4 [cornell|bunny|bunny-x16|soup]]\n");
        return 2;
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
