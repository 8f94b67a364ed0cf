// Intel Embree 3 behind the Accel interface, for bench/rays' comparison only (make
// bench-embree builds build/bench/rays-embree with RT_WITH_EMBREE; never part of the
// renderer). The same rays go through the same harness as our layouts:
// intersect -> rtcIntersect1, occluded -> rtcOccluded1, packets -> rtcIntersect16 /
// rtcOccluded16 (two 8-wide calls where the library has no native 16-wide kernel).
// Default build quality (medium), no robust flag. Triangles only.
#pragma once
#include <embree3/rtcore.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "accel/accel.h"
#include "platform/timer.h"

namespace rt::bench {

class EmbreeAccel final : public Accel {
public:
    // Builds on `threads` Embree (TBB) threads.
    EmbreeAccel(const Scene& scene, int threads) {
        if (!scene.spheres.empty()) {
            std::fprintf(stderr, "rays-embree: spheres are not compared (triangle scenes only)\n");
            std::exit(2);
        }
        const std::string config = "threads=" + std::to_string(threads);
        device_ = rtcNewDevice(config.c_str());
        if (device_ == nullptr) {
            std::fprintf(stderr, "rays-embree: rtcNewDevice failed (error %d)\n", int(rtcGetDeviceError(nullptr)));
            std::exit(1);
        }
        rtcSetDeviceMemoryMonitorFunction(device_, countBytes, &bytes_);
        native16_ = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0;
        // Build time: the scene and its buffers, not the device (Embree's thread pool
        // and CPU detection, made once per process in a renderer).
        const platform::Timer timer;
        scene_ = rtcNewScene(device_);
        RTCGeometry mesh = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
            mesh, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), scene.positions.size()));
        for (size_t i = 0; i < scene.positions.size(); ++i) {
            for (int axis = 0; axis < 3; ++axis) vertices[3 * i + axis] = scene.positions[i][axis];
        }
        auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            mesh, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), scene.triangles.size()));
        for (size_t i = 0; i < scene.triangles.size(); ++i) {
            for (int k = 0; k < 3; ++k) indices[3 * i + k] = scene.triangles[i].v[k];
        }
        rtcCommitGeometry(mesh);
        rtcAttachGeometry(scene_, mesh);
        rtcReleaseGeometry(mesh);
        rtcCommitScene(scene_);
        stats_.layout = "embree";
        stats_.width = 0;  // not exposed
        stats_.buildSeconds = timer.seconds();
        stats_.bytes = size_t(bytes_.load());
    }
    ~EmbreeAccel() override {
        rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
    }
    EmbreeAccel(const EmbreeAccel&) = delete;
    EmbreeAccel& operator=(const EmbreeAccel&) = delete;

    AccelStats stats() const override { return stats_; }

    // "Embree 3.13.5, rtcIntersect16": the library's version and the packet calls used.
    std::string describe() const {
        const auto version = [&](RTCDeviceProperty p) { return std::to_string(rtcGetDeviceProperty(device_, p)); };
        return "Embree " + version(RTC_DEVICE_PROPERTY_VERSION_MAJOR) + "." + version(RTC_DEVICE_PROPERTY_VERSION_MINOR) +
               "." + version(RTC_DEVICE_PROPERTY_VERSION_PATCH) +
               (native16_ ? ", packets: rtcIntersect16/rtcOccluded16" : ", packets: 2 x rtcIntersect8/rtcOccluded8");
    }

private:
    static bool countBytes(void* user, ssize_t bytes, bool /*post*/) {
        static_cast<std::atomic<long long>*>(user)->fetch_add(bytes);
        return true;
    }

    bool closestHit(const Ray& ray, Hit& hit) const override {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit rh;
        setRay(rh.ray, ray, ray.tMax);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene_, &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        hit = Hit{rh.ray.tfar, rh.hit.primID, rh.hit.u, rh.hit.v};
        return true;
    }

    // Open at tMax, as ours: a shadow ray aimed at a light's surface is not blocked by it.
    bool anyHit(const Ray& ray) const override {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRay r;
        setRay(r, ray, std::nextafter(ray.tMax, 0.0f));
        rtcOccluded1(scene_, &context, &r);
        return r.tfar == -kInfinity;
    }

    PacketMask closestHitPacket(const RayPacket& rays, PacketMask active, HitPacket& hits) const override {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        if (native16_) {
            alignas(64) int valid[16];
            alignas(64) RTCRayHit16 rh;
            fillPacket(rh.ray, rays, active, 0, valid, false);
            for (int i = 0; i < 16; ++i) rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect16(valid, scene_, &context, &rh);
            return readHits(rh, active, 0, hits);
        }
        PacketMask found = 0;
        for (int half = 0; half < kPacketSize; half += 8) {
            alignas(32) int valid[8];
            alignas(32) RTCRayHit8 rh;
            fillPacket(rh.ray, rays, active, half, valid, false);
            for (int i = 0; i < 8; ++i) rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect8(valid, scene_, &context, &rh);
            found |= readHits(rh, active, half, hits);
        }
        return found;
    }

    PacketMask anyHitPacket(const RayPacket& rays, PacketMask active) const override {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        if (native16_) {
            alignas(64) int valid[16];
            alignas(64) RTCRay16 r;
            fillPacket(r, rays, active, 0, valid, true);
            rtcOccluded16(valid, scene_, &context, &r);
            return occludedLanes(r, active, 0);
        }
        PacketMask blocked = 0;
        for (int half = 0; half < kPacketSize; half += 8) {
            alignas(32) int valid[8];
            alignas(32) RTCRay8 r;
            fillPacket(r, rays, active, half, valid, true);
            rtcOccluded8(valid, scene_, &context, &r);
            blocked |= occludedLanes(r, active, half);
        }
        return blocked;
    }

    static void setRay(RTCRay& r, const Ray& ray, float tfar) {
        r.org_x = ray.org.x;
        r.org_y = ray.org.y;
        r.org_z = ray.org.z;
        r.dir_x = ray.dir.x;
        r.dir_y = ray.dir.y;
        r.dir_z = ray.dir.z;
        r.tnear = 0.0f;
        r.tfar = tfar;
        r.time = 0.0f;
        r.mask = ~0u;
        r.id = 0;
        r.flags = 0;
    }

    // Lanes first .. first + N - 1 of `rays` into an Embree packet of N (8 or 16).
    template <class EmbreeRays>
    static void fillPacket(EmbreeRays& r, const RayPacket& rays, PacketMask active, int first, int* valid,
                           bool openAtTMax) {
        constexpr int N = sizeof(r.tnear) / sizeof(float);
        for (int i = 0; i < N; ++i) {
            const int lane = first + i;
            valid[i] = (active >> lane & 1u) ? -1 : 0;
            r.org_x[i] = rays.org[0][lane];
            r.org_y[i] = rays.org[1][lane];
            r.org_z[i] = rays.org[2][lane];
            r.dir_x[i] = rays.dir[0][lane];
            r.dir_y[i] = rays.dir[1][lane];
            r.dir_z[i] = rays.dir[2][lane];
            r.tnear[i] = 0.0f;
            r.tfar[i] = openAtTMax ? std::nextafter(rays.tMax[lane], 0.0f) : rays.tMax[lane];
            r.time[i] = 0.0f;
            r.mask[i] = ~0u;
            r.id[i] = 0;
            r.flags[i] = 0;
        }
    }

    template <class EmbreeRayHits>
    static PacketMask readHits(const EmbreeRayHits& rh, PacketMask active, int first, HitPacket& hits) {
        constexpr int N = sizeof(rh.hit.geomID) / sizeof(unsigned);
        PacketMask found = 0;
        for (int i = 0; i < N; ++i) {
            const int lane = first + i;
            if (!(active >> lane & 1u) || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
            hits.set(lane, Hit{rh.ray.tfar[i], rh.hit.primID[i], rh.hit.u[i], rh.hit.v[i]});
            found |= 1u << lane;
        }
        return found;
    }

    template <class EmbreeRays>
    static PacketMask occludedLanes(const EmbreeRays& r, PacketMask active, int first) {
        constexpr int N = sizeof(r.tnear) / sizeof(float);
        PacketMask blocked = 0;
        for (int i = 0; i < N; ++i) {
            if ((active >> (first + i) & 1u) && r.tfar[i] == -kInfinity) blocked |= 1u << (first + i);
        }
        return blocked;
    }

    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::atomic<long long> bytes_{0};
    bool native16_ = false;
    AccelStats stats_;
};

}  // namespace rt::bench
