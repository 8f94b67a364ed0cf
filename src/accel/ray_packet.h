// Packets of rays for coherent queries (the camera rays of a pixel block, shadow
// rays toward one point): structure of arrays, 64-byte aligned, with a mask of the
// lanes in use. Lane i of a packet is the ray (org[.][i], dir[.][i], tMax[i]); a
// query reads and writes only the lanes whose bit is set in its active mask.
#pragma once
#include <cstdint>

#include "core/ray.h"

namespace rt {

// Rays per packet: a 4x4 pixel block. The same in every build, whatever the SIMD
// width (the kernels take it in kPacketSize / lane-width steps).
constexpr int kPacketSize = 16;

// Bit i: lane i.
using PacketMask = uint32_t;
static_assert(kPacketSize <= 32, "a PacketMask holds one bit per lane");
constexpr PacketMask kAllLanes = kPacketSize == 32 ? ~0u : (1u << kPacketSize) - 1u;

struct alignas(64) RayPacket {
    float org[3][kPacketSize];  // [axis][lane]
    float dir[3][kPacketSize];
    float tMax[kPacketSize];

    Ray ray(int lane) const {
        return Ray{Vec3(org[0][lane], org[1][lane], org[2][lane]), Vec3(dir[0][lane], dir[1][lane], dir[2][lane]),
                   tMax[lane]};
    }
    void set(int lane, const Ray& ray) {
        for (int axis = 0; axis < 3; ++axis) {
            org[axis][lane] = ray.org[axis];
            dir[axis][lane] = ray.dir[axis];
        }
        tMax[lane] = ray.tMax;
    }
};

struct alignas(64) HitPacket {
    float t[kPacketSize];
    uint32_t prim[kPacketSize];
    float u[kPacketSize];
    float v[kPacketSize];
    uint32_t instance[kPacketSize];  // Hit::instance

    Hit hit(int lane) const { return Hit{t[lane], prim[lane], u[lane], v[lane], instance[lane]}; }
    void set(int lane, const Hit& hit) {
        t[lane] = hit.t;
        prim[lane] = hit.prim;
        u[lane] = hit.u;
        v[lane] = hit.v;
        instance[lane] = hit.instance;
    }
};

}  // namespace rt
