// Single-ray traversal of a wide BVH, for incoherent rays: all children of a node
// tested at once, the hit ones pushed and sorted so the nearest is visited first
// (Wald, Benthin & Boulos, "Getting Rid of Packets", IRT 2008), leaves tested
// kSimdWidth triangles at a time. Written once over the lane type and the node
// layout; closest-hit and any-hit (early exit) are instantiations.
#pragma once
#include <cassert>
#include <cmath>

#include "accel/bvh_build.h"
#include "accel/slab_test.h"
#include "accel/sphere_test.h"
#include "accel/triangle_test.h"
#include "accel/triangle_test_simd.h"
#include "accel/wide_node.h"
#include "core/ray.h"

namespace rt {

// A read-only view of one wide BVH's arrays.
template <class Node>
struct WideBvhView {
    const Node* nodes = nullptr;  // nodes[0] is the root; null when the tree is empty
    const TriangleBlock* blocks = nullptr;
    const WideSphere* spheres = nullptr;
    bool hasTriangles = false;
    // Where traversal starts: the root node, or the one leaf of a tree that is a
    // single leaf (one sphere, a few triangles), whose exact tests need no box test.
    ChildRef root = ChildRef::inner(0);
};

// Entries a traversal stack needs for a tree of `depth` levels (leaves counted): a
// node visited at level L has at most (kWideWidth - 1) (L - 1) deferred entries
// below it and pushes at most kWideWidth; inner nodes are at levels below depth.
constexpr int wideStackEntries(int depth) { return (kWideWidth - 1) * (depth - 1) + 1; }
// Wide trees are never deeper than the binary tree plus the leaf level.
constexpr int kWideStackCapacity = wideStackEntries(kBvhMaxDepth + 1);

// Pushes `pushed` onto a traversal stack of `size` entries (plain push for any-hit
// traversal); otherwise keeps the entries from `base` up sorted far to near, so the
// nearest child ends on top.
template <bool kAnyHit, typename Entry>
inline void pushChild(Entry* stack, int& size, int base, const Entry& pushed) {
    assert(size < kWideStackCapacity);
    int i = size++;
    if constexpr (!kAnyHit)
        for (; i > base && stack[i - 1].tEntry < pushed.tEntry; --i) stack[i] = stack[i - 1];
    stack[i] = pushed;
}

// The per-ray set-up of the slab test: broadcast origin and inverse direction, and
// the near and far plane of each axis (by the sign of the inverse direction).
struct WideBoxRay {
    platform::vfloat org[3], invDir[3];
    int nearPlane[3], farPlane[3];

    WideBoxRay(const Vec3& origin, const Vec3& invDirection) {
        for (int axis = 0; axis < 3; ++axis) {
            org[axis] = origin[axis];
            invDir[axis] = invDirection[axis];
            nearPlane[axis] = 2 * axis + (std::signbit(invDirection[axis]) ? 1 : 0);
            farPlane[axis] = 2 * axis + (std::signbit(invDirection[axis]) ? 0 : 1);
        }
    }
};

// The per-ray set-up of the triangle test, broadcast: WatertightRay's axis order,
// the origin in that order, and the shear.
struct WideTriangleRay {
    int axisOrder[3];  // kx, ky, kz
    platform::vfloat orgPermuted[3], sx, sy, sz;

    WideTriangleRay() = default;  // unset: for trees without triangles
    WideTriangleRay(const Vec3& origin, int kx, int ky, int kz, float shearX, float shearY, float shearZ)
        : axisOrder{kx, ky, kz}, sx(shearX), sy(shearY), sz(shearZ) {
        for (int i = 0; i < 3; ++i) orgPermuted[i] = origin[axisOrder[i]];
    }
    explicit WideTriangleRay(const WatertightRay& w) : WideTriangleRay(w.org, w.kx, w.ky, w.kz, w.sx, w.sy, w.sz) {}
};

// Everything a single-ray traversal needs, made once per ray. The triangle set-up
// (a third of the per-ray set-up: permutation, shear, broadcasts) only when the
// tree has triangles; sphere-only scenes skip it.
struct WideRay {
    Vec3 org, dir;
    WideBoxRay box;
    WideTriangleRay triangle;

    WideRay(const Ray& ray, bool withTriangles)
        : org(ray.org), dir(ray.dir), box(ray.org, 1.0f / ray.dir),
          triangle(withTriangles ? WideTriangleRay(WatertightRay(ray.org, ray.dir)) : WideTriangleRay()) {}
};

// The slab test (slab_test.h) of every child against one ray: the hit children as
// bits, their entry distances in tEntry.
template <class Node>
inline uint32_t hitChildren(const Node& node, const WideBoxRay& ray, float tMax, float* tEntry) {
    using platform::vfloat;
    uint32_t hits = 0;
    for (int chunk = 0; chunk < kWideChunks; ++chunk) {
        vfloat tNear(0.0f), tFar(tMax);
        for (int axis = 0; axis < 3; ++axis) {
            tNear = max((node.plane(ray.nearPlane[axis], chunk) - ray.org[axis]) * ray.invDir[axis], tNear);
            tFar = min((node.plane(ray.farPlane[axis], chunk) - ray.org[axis]) * ray.invDir[axis] * vfloat(kFarWidening),
                       tFar);
        }
        hits |= (tNear <= tFar).bits() << (chunk * platform::kSimdWidth);
        tNear.store(tEntry + chunk * platform::kSimdWidth);
    }
    return hits & node.validChildren();
}

// The block's triangles against one ray; tMax shrinks to each closer hit. Any-hit
// returns at the first hit and leaves `closest` alone.
template <bool kAnyHit>
inline bool intersectBlock(const TriangleBlock& block, const WideTriangleRay& ray, float& tMax, Hit& closest) {
    using platform::vfloat;
    bool found = false;
    for (int chunk = 0; chunk < kWideChunks; ++chunk) {
        const int offset = chunk * platform::kSimdWidth;
        vfloat v[3][3];
        for (int vertex = 0; vertex < 3; ++vertex) {
            for (int i = 0; i < 3; ++i) {
                v[vertex][i] = vfloat::load(block.v[vertex][ray.axisOrder[i]] + offset) - ray.orgPermuted[i];
            }
        }
        const TriangleLanes lanes = intersectTriangleLanes(v[0], v[1], v[2], ray.sx, ray.sy, ray.sz, tMax);
        if (platform::none(lanes.hit)) continue;
        if (kAnyHit) return true;
        const float t = platform::reduceMin(select(lanes.hit, lanes.t, vfloat(kInfinity)));
        const int lane = platform::lowestBit((lanes.hit & (lanes.t == vfloat(t))).bits());
        float u, bv;
        lanes.barycentrics(lane, u, bv);
        closest = Hit{t, block.prim[offset + lane], u, bv};
        tMax = t;
        found = true;
    }
    return found;
}

template <bool kAnyHit>
inline bool intersectSpheres(const WideSphere* spheres, int count, const Vec3& org, const Vec3& dir, float& tMax,
                             Hit& closest) {
    bool found = false;
    for (int i = 0; i < count; ++i) {
        float t;
        if (!intersectSphere(org, dir, spheres[i].center, spheres[i].radius, tMax, t)) continue;
        if (kAnyHit) return true;
        found = true;
        tMax = t;
        closest = Hit{t, spheres[i].prim, 0.0f, 0.0f};
    }
    return found;
}

// Closest hit with t in (0, tMax] into `closest`, or (kAnyHit) whether there is any.
template <class Node, bool kAnyHit>
bool traverseWide(const WideBvhView<Node>& bvh, const Ray& ray, float tMax, Hit& closest) {
    if (bvh.nodes == nullptr) return false;
    const WideRay wideRay(ray, bvh.hasTriangles);
    struct Entry {
        ChildRef ref;
        float tEntry;
    };
    Entry stack[kWideStackCapacity];
    int size = 0;
    stack[size++] = Entry{bvh.root, 0.0f};
    bool found = false;
    while (size > 0) {
        const Entry entry = stack[--size];
        if (entry.tEntry > cullDistance(tMax)) continue;
        if (entry.ref.isInner()) {
            const Node& node = bvh.nodes[entry.ref.index()];
            alignas(64) float tEntry[kWideWidth];
            uint32_t hits = hitChildren(node, wideRay.box, cullDistance(tMax), tEntry);
            // Push in slot order, then insertion-sort the new entries far to near,
            // so the nearest ends on top.
            const int base = size;
            for (; hits != 0; hits &= hits - 1) {
                const int slot = platform::lowestBit(hits);
                pushChild<kAnyHit>(stack, size, base, Entry{node.child[slot], tEntry[slot]});
            }
        } else if (entry.ref.isSpheres()) {
            if (intersectSpheres<kAnyHit>(bvh.spheres + entry.ref.index(), entry.ref.count(), wideRay.org, wideRay.dir,
                                          tMax, closest)) {
                if (kAnyHit) return true;
                found = true;
            }
        } else if (intersectBlock<kAnyHit>(bvh.blocks[entry.ref.index()], wideRay.triangle, tMax, closest)) {
            if (kAnyHit) return true;
            found = true;
        }
    }
    return found;
}

}  // namespace rt
