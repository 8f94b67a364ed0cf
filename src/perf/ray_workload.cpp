#include "perf/ray_workload.h"

#include <algorithm>
#include <cstring>

#include "accel/aabb.h"
#include "core/frame.h"
#include "core/rng.h"
#include "core/spawn.h"
#include "core/warp.h"
#include "platform/threads.h"
#include "platform/timer.h"
#include "render/camera.h"
#include "scene/surface.h"

namespace rt::perf {

namespace {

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

}  // namespace

void RaySet::add(int lane, const Ray& ray, bool use) {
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

RayWorkload makeRayWorkload(const Scene& scene, const Accel& reference, int size) {
    Camera cameraSettings = scene.camera;
    cameraSettings.width = cameraSettings.height = size;
    const CameraRays camera(cameraSettings);
    const Vec3 light = lightPoint(scene);
    RayWorkload w;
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
                    const Vec3 shadowDir = glm::normalize(light - sp.p);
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

const RaySet& raysOf(const RayWorkload& w, RayKind kind) {
    return kind <= kCameraPacket ? w.camera : kind == kDiffuse ? w.diffuse : w.shadow;
}

double PassTimes::seconds() const {
    double sum = 0.0;
    for (double t : task) sum += t;
    return sum / platform::threadCount();
}

void tracePass(const Accel& accel, const RayWorkload& w, RayKind kind, RayAnswers& out, PassTimes& times) {
    const RaySet& set = raysOf(w, kind);
    out.t.assign(set.rays.size(), -kInfinity);
    out.prim.assign(set.rays.size(), kNoPrimitive);
    const int tasks = static_cast<int>((set.packets.size() + kPacketsPerTask - 1) / kPacketsPerTask);
    times.task.resize(tasks, 1e30);
    std::vector<double> taskSeconds(tasks);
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
        taskSeconds[task] = taskTimer.seconds();
    });
    times.wall = std::min(times.wall, timer.seconds());
    double sum = 0.0;
    for (int task = 0; task < tasks; ++task) {
        times.task[task] = std::min(times.task[task], taskSeconds[task]);
        sum += taskSeconds[task];
    }
    times.passes.push_back(sum / platform::threadCount());
}

size_t mismatches(const RaySet& set, const RayAnswers& got, const RayAnswers& reference) {
    size_t wrong = 0;
    for (size_t i = 0; i < set.rays.size(); ++i) {
        if (set.used(i)) wrong += std::memcmp(&got.t[i], &reference.t[i], sizeof(float)) != 0;
    }
    return wrong;
}

}  // namespace rt::perf
