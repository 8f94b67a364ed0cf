// Packet traversal of a wide BVH, for coherent rays (a pixel block's camera rays,
// shadow rays toward one point). The packet is split into groups of rays with the
// same direction octant and the same triangle-test axis order, so the near planes
// and the vertex permutation are chosen once per group. Per node, the children are
// first culled against the whole group with interval arithmetic over its origins
// and inverse directions (Wald, Boulos & Shirley, "Ray Tracing Deformable Scenes
// Using Dynamic Bounding Volume Hierarchies", ACM TOG 26(1), 2007, sec. 4.2); the
// rays that reach a node are then tested exactly, by whichever loop is shorter:
// each surviving child against kSimdWidth rays at a time, or each ray against all
// children at once (the single-ray test). Leaves likewise: each triangle against
// kSimdWidth rays, or each ray against the whole block. Results are the single-ray
// results bit for bit: every ray gets the same slab and triangle tests, and the
// interval test only culls children that no ray of the group can hit.
#pragma once
#include <algorithm>
#include <cassert>

#include "accel/accel.h"
#include "accel/ray_packet.h"
#include "accel/wide_traverse.h"

namespace rt {

constexpr int kPacketChunks = kPacketSize / platform::kSimdWidth;
static_assert(kPacketSize % platform::kSimdWidth == 0);

// The lanes of chunk `chunk` of a packet mask.
inline uint32_t chunkLanes(PacketMask mask, int chunk) {
    constexpr uint32_t kChunkMask = (1u << platform::kSimdWidth) - 1u;
    return (mask >> (chunk * platform::kSimdWidth)) & kChunkMask;
}

// Which group a ray belongs to: its octant and its triangle-test axis order.
inline int packetGroupKey(const Vec3& dir) {
    int kx, ky, kz;
    WatertightRay::axisOrder(dir, kx, ky, kz);
    int octant = 0;
    for (int axis = 0; axis < 3; ++axis) octant |= (std::signbit(1.0f / dir[axis]) ? 1 : 0) << axis;
    return octant | (3 * kz + kx) << 3;
}

// The rays of one group with their set-up, lanes outside the group filled with a
// copy of one inside (every lane holds a ray of the group; the others' results are
// masked off).
struct PacketGroup {
    PacketMask lanes;
    int nearPlane[3], farPlane[3];
    int axisOrder[3];  // kx, ky, kz, the same for every ray of the group
    alignas(64) float org[3][kPacketSize];
    alignas(64) float dir[3][kPacketSize];
    alignas(64) float invDir[3][kPacketSize];
    alignas(64) float sx[kPacketSize], sy[kPacketSize], sz[kPacketSize];
    alignas(64) float tMax[kPacketSize];
    // Bounds over the group, for the interval test, which needs finite, non-zero
    // inverse directions (no 0 * inf).
    float orgLo[3], orgHi[3], invLo[3], invHi[3];
    bool intervalUsable = true;

    PacketGroup(const RayPacket& rays, PacketMask groupLanes) : lanes(groupLanes) {
        using platform::vfloat;
        const int first = platform::lowestBit(groupLanes);
        for (int lane = 0; lane < kPacketSize; ++lane) {
            const int from = groupLanes >> lane & 1u ? lane : first;
            for (int axis = 0; axis < 3; ++axis) {
                org[axis][lane] = rays.org[axis][from];
                dir[axis][lane] = rays.dir[axis][from];
            }
            tMax[lane] = rays.tMax[from];
        }
        const Vec3 firstDir(dir[0][first], dir[1][first], dir[2][first]);
        WatertightRay::axisOrder(firstDir, axisOrder[0], axisOrder[1], axisOrder[2]);
        for (int axis = 0; axis < 3; ++axis) {
            const bool negative = std::signbit(1.0f / firstDir[axis]);
            nearPlane[axis] = 2 * axis + (negative ? 1 : 0);
            farPlane[axis] = 2 * axis + (negative ? 0 : 1);
            orgLo[axis] = invLo[axis] = kInfinity;
            orgHi[axis] = invHi[axis] = -kInfinity;
        }
        // The divisions of WideRay and WatertightRay, kSimdWidth lanes at a time.
        for (int chunk = 0; chunk < kPacketChunks; ++chunk) {
            const int offset = chunk * platform::kSimdWidth;
            for (int axis = 0; axis < 3; ++axis) {
                const vfloat o = vfloat::load(org[axis] + offset);
                const vfloat inv = vfloat(1.0f) / vfloat::load(dir[axis] + offset);
                inv.store(invDir[axis] + offset);
                orgLo[axis] = std::min(orgLo[axis], platform::reduceMin(o));
                orgHi[axis] = std::max(orgHi[axis], platform::reduceMax(o));
                const platform::vmask usable = (inv < vfloat(kInfinity)) & (inv > vfloat(-kInfinity)) & !(inv == vfloat(0.0f));
                if (platform::none(!usable)) {
                    invLo[axis] = std::min(invLo[axis], platform::reduceMin(inv));
                    invHi[axis] = std::max(invHi[axis], platform::reduceMax(inv));
                } else {
                    intervalUsable = false;
                }
            }
            const vfloat dirZ = vfloat::load(dir[axisOrder[2]] + offset);
            (vfloat::load(dir[axisOrder[0]] + offset) / dirZ).store(sx + offset);
            (vfloat::load(dir[axisOrder[1]] + offset) / dirZ).store(sy + offset);
            (vfloat(1.0f) / dirZ).store(sz + offset);
        }
    }

    // Lane `lane` as a single ray, for the loops over rays.
    WideBoxRay boxRay(int lane) const {
        return WideBoxRay(Vec3(org[0][lane], org[1][lane], org[2][lane]),
                          Vec3(invDir[0][lane], invDir[1][lane], invDir[2][lane]));
    }
    WideTriangleRay triangleRay(int lane) const {
        return WideTriangleRay(Vec3(org[0][lane], org[1][lane], org[2][lane]), axisOrder[0], axisOrder[1], axisOrder[2],
                               sx[lane], sy[lane], sz[lane]);
    }
};

// Writes every child plane to planes[p][slot]; returns the children that some ray
// of the group may hit with t in [0, tCull]. With kInterval, the slab test on
// intervals: every (plane - org) * invDir of the group lies between the extremes of
// the four corner products (rounding is monotone), so the test is conservative.
// Without, every valid child.
template <class Node, bool kInterval>
inline uint32_t groupChildren(const Node& node, const PacketGroup& g, float tCull, float planes[6][kWideWidth]) {
    using platform::vfloat;
    uint32_t hits = 0;
    for (int chunk = 0; chunk < kWideChunks; ++chunk) {
        const int offset = chunk * platform::kSimdWidth;
        vfloat tNear(0.0f), tFar(tCull);
        for (int axis = 0; axis < 3; ++axis) {
            const vfloat nearPlane = node.plane(g.nearPlane[axis], chunk);
            const vfloat farPlane = node.plane(g.farPlane[axis], chunk);
            nearPlane.store(planes[g.nearPlane[axis]] + offset);
            farPlane.store(planes[g.farPlane[axis]] + offset);
            if constexpr (!kInterval) continue;
            const vfloat invLo(g.invLo[axis]), invHi(g.invHi[axis]);
            const vfloat nearLo = nearPlane - vfloat(g.orgHi[axis]), nearHi = nearPlane - vfloat(g.orgLo[axis]);
            tNear = max(min(min(nearLo * invLo, nearLo * invHi), min(nearHi * invLo, nearHi * invHi)), tNear);
            const vfloat farLo = farPlane - vfloat(g.orgHi[axis]), farHi = farPlane - vfloat(g.orgLo[axis]);
            tFar = min(max(max(farLo * invLo, farLo * invHi), max(farHi * invLo, farHi * invHi)) * vfloat(kFarWidening),
                       tFar);
        }
        hits |= (tNear <= tFar).bits() << offset;
    }
    return (kInterval ? hits : ~0u) & node.validChildren();
}

// Traversal state of one group: per-lane tMax and closest hit, and the lanes that
// have a hit (closest-hit) or are occluded (any-hit).
struct PacketState {
    alignas(64) float tMax[kPacketSize];
    HitPacket closest{};
    PacketMask found = 0;
};

// The rays of `rays` that hit each child (childRays[slot]) and their nearest entry.
template <class Node>
inline void hitChildrenPacket(const Node& node, const PacketGroup& g, const PacketState& state, PacketMask rays,
                              uint32_t candidates, const float planes[6][kWideWidth], PacketMask childRays[kWideWidth],
                              float childEntry[kWideWidth]) {
    using platform::vfloat;
    if (platform::bitCount(rays) < platform::bitCount(candidates)) {
        // Fewer rays than children: each ray against all children at once.
        for (; rays != 0; rays &= rays - 1) {
            const int lane = platform::lowestBit(rays);
            alignas(64) float tEntry[kWideWidth];
            for (uint32_t hits = hitChildren(node, g.boxRay(lane), cullDistance(state.tMax[lane]), tEntry) & candidates;
                 hits != 0; hits &= hits - 1) {
                const int slot = platform::lowestBit(hits);
                childRays[slot] |= 1u << lane;
                childEntry[slot] = tEntry[slot] < childEntry[slot] ? tEntry[slot] : childEntry[slot];
            }
        }
        return;
    }
    // Each child against kSimdWidth rays at a time.
    for (int chunk = 0; chunk < kPacketChunks; ++chunk) {
        const uint32_t lanesInChunk = chunkLanes(rays, chunk);
        if (lanesInChunk == 0) continue;
        const int offset = chunk * platform::kSimdWidth;
        const platform::vmask live = platform::vmask::fromBits(lanesInChunk);
        vfloat org[3], invDir[3];
        for (int axis = 0; axis < 3; ++axis) {
            org[axis] = vfloat::load(g.org[axis] + offset);
            invDir[axis] = vfloat::load(g.invDir[axis] + offset);
        }
        const vfloat tCull = vfloat::load(state.tMax + offset) * vfloat(kCullSlack);
        for (uint32_t bits = candidates; bits != 0; bits &= bits - 1) {
            const int slot = platform::lowestBit(bits);
            vfloat tNear(0.0f), tFar = tCull;
            for (int axis = 0; axis < 3; ++axis) {
                tNear = max((vfloat(planes[g.nearPlane[axis]][slot]) - org[axis]) * invDir[axis], tNear);
                tFar = min((vfloat(planes[g.farPlane[axis]][slot]) - org[axis]) * invDir[axis] * vfloat(kFarWidening), tFar);
            }
            const platform::vmask hit = (tNear <= tFar) & live;
            if (platform::none(hit)) continue;
            childRays[slot] |= hit.bits() << offset;
            const float nearest = platform::reduceMin(select(hit, tNear, vfloat(kInfinity)));
            childEntry[slot] = nearest < childEntry[slot] ? nearest : childEntry[slot];
        }
    }
}

template <bool kAnyHit>
inline void intersectBlockPacket(const TriangleBlock& block, int count, const PacketGroup& g, PacketMask rays,
                                 PacketState& state) {
    using platform::vfloat;
    if (platform::bitCount(rays) < count) {
        // Fewer rays than triangles: each ray against the whole block.
        for (; rays != 0; rays &= rays - 1) {
            const int lane = platform::lowestBit(rays);
            Hit hit;
            if (!intersectBlock<kAnyHit>(block, g.triangleRay(lane), state.tMax[lane], hit)) continue;
            state.found |= 1u << lane;
            if (!kAnyHit) state.closest.set(lane, hit);
        }
        return;
    }
    // Each triangle against kSimdWidth rays at a time.
    for (int chunk = 0; chunk < kPacketChunks; ++chunk) {
        const uint32_t lanesInChunk = chunkLanes(rays, chunk);
        if (lanesInChunk == 0) continue;
        const int offset = chunk * platform::kSimdWidth;
        vfloat org[3];
        for (int i = 0; i < 3; ++i) org[i] = vfloat::load(g.org[g.axisOrder[i]] + offset);
        const vfloat sx = vfloat::load(g.sx + offset), sy = vfloat::load(g.sy + offset), sz = vfloat::load(g.sz + offset);
        platform::vmask live = platform::vmask::fromBits(lanesInChunk);
        for (int j = 0; j < count; ++j) {
            vfloat v[3][3];
            for (int vertex = 0; vertex < 3; ++vertex) {
                for (int i = 0; i < 3; ++i) v[vertex][i] = vfloat(block.v[vertex][g.axisOrder[i]][j]) - org[i];
            }
            const vfloat tMax = vfloat::load(state.tMax + offset);
            const TriangleLanes lanes = intersectTriangleLanes(v[0], v[1], v[2], sx, sy, sz, tMax);
            const platform::vmask hit = lanes.hit & live;
            if (platform::none(hit)) continue;
            state.found |= hit.bits() << offset;
            if (kAnyHit) {
                live = live & !hit;
                if (platform::none(live)) break;
                continue;
            }
            const vfloat invDet = vfloat(1.0f) / lanes.det;
            select(hit, lanes.t, tMax).store(state.tMax + offset);
            select(hit, lanes.t, vfloat::load(state.closest.t + offset)).store(state.closest.t + offset);
            select(hit, lanes.e1 * invDet, vfloat::load(state.closest.u + offset)).store(state.closest.u + offset);
            select(hit, lanes.e2 * invDet, vfloat::load(state.closest.v + offset)).store(state.closest.v + offset);
            for (uint32_t bits = hit.bits(); bits != 0; bits &= bits - 1) {
                state.closest.prim[offset + platform::lowestBit(bits)] = block.prim[j];
            }
        }
    }
}

template <bool kAnyHit>
inline void intersectSpheresPacket(const WideSphere* spheres, int count, const PacketGroup& g, PacketMask rays,
                                   PacketState& state) {
    for (; rays != 0; rays &= rays - 1) {
        const int lane = platform::lowestBit(rays);
        const Vec3 org(g.org[0][lane], g.org[1][lane], g.org[2][lane]);
        const Vec3 dir(g.dir[0][lane], g.dir[1][lane], g.dir[2][lane]);
        Hit hit;
        if (!intersectSpheres<kAnyHit>(spheres, count, org, dir, state.tMax[lane], hit)) continue;
        state.found |= 1u << lane;
        if (!kAnyHit) state.closest.set(lane, hit);
    }
}

// The largest tMax among `rays`.
inline float maxTMax(const PacketState& state, PacketMask rays) {
    using platform::vfloat;
    float result = -kInfinity;
    for (int chunk = 0; chunk < kPacketChunks; ++chunk) {
        const uint32_t lanes = chunkLanes(rays, chunk);
        if (lanes == 0) continue;
        const vfloat tMax = vfloat::load(state.tMax + chunk * platform::kSimdWidth);
        result = std::max(result, platform::reduceMax(select(platform::vmask::fromBits(lanes), tMax, vfloat(-kInfinity))));
    }
    return result;
}

template <class Node, bool kAnyHit, bool kInterval>
void traverseGroup(const WideBvhView<Node>& bvh, const PacketGroup& g, PacketState& state) {
    struct Entry {
        ChildRef ref;
        PacketMask rays;
        float tEntry;  // the nearest entry among the rays
    };
    Entry stack[kWideStackCapacity];
    int size = 0;
    stack[size++] = Entry{bvh.root, g.lanes, 0.0f};
    while (size > 0) {
        Entry entry = stack[--size];
        if (kAnyHit) {
            entry.rays &= ~state.found;
            if (entry.rays == 0) continue;
        }
        const float tCull = cullDistance(maxTMax(state, entry.rays));
        if (entry.tEntry > tCull) continue;
        if (!entry.ref.isInner()) {
            if (entry.ref.isSpheres()) {
                intersectSpheresPacket<kAnyHit>(bvh.spheres + entry.ref.index(), entry.ref.count(), g, entry.rays, state);
            } else {
                intersectBlockPacket<kAnyHit>(bvh.blocks[entry.ref.index()], entry.ref.count(), g, entry.rays, state);
            }
            if (kAnyHit && (g.lanes & ~state.found) == 0) return;
            continue;
        }
        const Node& node = bvh.nodes[entry.ref.index()];
        alignas(64) float planes[6][kWideWidth];
        const uint32_t candidates = groupChildren<Node, kInterval>(node, g, tCull, planes);
        if (candidates == 0) continue;
        PacketMask childRays[kWideWidth] = {};
        float childEntry[kWideWidth];
        for (float& t : childEntry) t = kInfinity;
        hitChildrenPacket(node, g, state, entry.rays, candidates, planes, childRays, childEntry);
        // Push far to near, so the nearest ends on top.
        const int base = size;
        for (uint32_t bits = candidates; bits != 0; bits &= bits - 1) {
            const int slot = platform::lowestBit(bits);
            if (childRays[slot] == 0) continue;
            pushChild<kAnyHit>(stack, size, base, Entry{node.child[slot], childRays[slot], childEntry[slot]});
        }
    }
}

// The packet query for the `active` lanes: closest hits into `hits` (kAnyHit: none).
// Returns the lanes that hit (kAnyHit: that are occluded).
template <class Node, bool kAnyHit>
PacketMask tracePacket(const WideBvhView<Node>& bvh, const RayPacket& rays, PacketMask active, HitPacket* hits) {
    if (bvh.nodes == nullptr) return 0;
    active &= kAllLanes;
    int keys[kPacketSize];
    for (uint32_t bits = active; bits != 0; bits &= bits - 1) {
        const int lane = platform::lowestBit(bits);
        keys[lane] = packetGroupKey(Vec3(rays.dir[0][lane], rays.dir[1][lane], rays.dir[2][lane]));
    }
    PacketMask result = 0;
    while (active != 0) {
        const int key = keys[platform::lowestBit(active)];
        PacketMask lanes = 0;
        for (uint32_t bits = active; bits != 0; bits &= bits - 1) {
            const int lane = platform::lowestBit(bits);
            if (keys[lane] == key) lanes |= 1u << lane;
        }
        active &= ~lanes;
        const PacketGroup group(rays, lanes);
        PacketState state;
        for (int lane = 0; lane < kPacketSize; ++lane) {
            // Any-hit is open at tMax, as occluded() is.
            state.tMax[lane] = kAnyHit ? Accel::openEnd(group.tMax[lane]) : group.tMax[lane];
        }
        if (group.intervalUsable) {
            traverseGroup<Node, kAnyHit, true>(bvh, group, state);
        } else {
            traverseGroup<Node, kAnyHit, false>(bvh, group, state);
        }
        result |= state.found;
        if (kAnyHit) continue;
        for (uint32_t bits = state.found; bits != 0; bits &= bits - 1) {
            const int lane = platform::lowestBit(bits);
            hits->set(lane, state.closest.hit(lane));
        }
    }
    return result;
}

}  // namespace rt
