// Fixed ray sets for measuring the ray kernels through the Accel API, shared by
// bench/rays (layouts side by side) and `render --bench` (the default layout):
// camera rays in 4x4 pixel blocks (one packet each), and from every camera hit one
// cosine-distributed diffuse bounce ray and one shadow ray toward a point near the
// light. Rays are made once; every pass traces the same ones.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "accel/accel.h"
#include "scene/scene.h"

namespace rt::perf {

// Rays stored both ways: single-ray kernels read `rays`, packet kernels `packets`
// (lane i of packet p is rays[kPacketSize * p + i], active where `active` says).
struct RaySet {
    std::vector<Ray> rays;
    std::vector<RayPacket> packets;
    std::vector<PacketMask> active;
    size_t count = 0;  // active rays

    void add(int lane, const Ray& ray, bool use);
    bool used(size_t i) const { return active[i / kPacketSize] >> (i % kPacketSize) & 1u; }
};

struct RayWorkload {
    RaySet camera, diffuse, shadow;
};

// size x size camera rays through pixel centres; the bounce and shadow rays of each
// camera hit, found with `reference`. A pure function of (scene, size, reference's answers).
RayWorkload makeRayWorkload(const Scene& scene, const Accel& reference, int size);

enum RayKind { kCameraSingle, kCameraPacket, kDiffuse, kShadowSingle, kShadowPacket, kRayKindCount };
constexpr const char* kRayKindNames[kRayKindCount] = {"camera, single", "camera, packets", "diffuse, single",
                                                      "shadow, single", "shadow, packets"};

const RaySet& raysOf(const RayWorkload& w, RayKind kind);

// One pass's answers, one entry per ray: closest t (or -inf for a miss) and the
// primitive; for occlusion t is 1 or 0.
struct RayAnswers {
    std::vector<float> t;
    std::vector<uint32_t> prim;
};

// Seconds: each task's fastest run over the passes so far, the fastest whole pass, and
// every pass's own sum of task times over the thread count (its spread is the noise
// that render --bench --baseline judges a ratio against).
struct PassTimes {
    std::vector<double> task;
    double wall = 1e30;
    std::vector<double> passes;

    // The time a pass takes when no task is slowed by anything outside it: the sum
    // of the fastest task times over the thread count. On a machine shared with other
    // jobs a task that was descheduled is thus measured again in a later pass.
    double seconds() const;
};

// Rays per task handed to the threads: 32 packets of 16 (about 0.1 ms of work).
constexpr int kPacketsPerTask = 32;

// Traces every active ray of the kind's set once on platform::threadCount() threads,
// writing out and folding the task times into times.
void tracePass(const Accel& accel, const RayWorkload& w, RayKind kind, RayAnswers& out, PassTimes& times);

// Rays whose answer differs from the reference's: t (or occlusion) bit for bit. A
// different primitive at the same t is a tie (a shared edge), not an error.
size_t mismatches(const RaySet& set, const RayAnswers& got, const RayAnswers& reference);

}  // namespace rt::perf
