// Scalar traversal of a binary BVH (bvh_build.h's nodes), one box at a time: the
// binary layout's (accel/bvh.cpp) and the instance accel's top level
// (accel/instance_accel.cpp), which differ only in what a leaf holds.
#pragma once
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>

#include "accel/bvh_build.h"

#include "accel/aabb.h"
#include "accel/slab_test.h"
#include "core/ray.h"

namespace rt {

// The per-ray part of the slab test (slab_test.h).
struct BoxRay {
    Vec3 org;
    Vec3 invDir;
    std::array<bool, 3> negative;

    explicit BoxRay(const Ray& ray) : org(ray.org), invDir(1.0f / ray.dir) {
        for (int axis = 0; axis < 3; ++axis) negative[axis] = std::signbit(invDir[axis]);
    }
};

// Whether the ray meets the box for some t in [0, tMax]; tEntry is where it enters.
inline bool hitBox(const Aabb& box, const BoxRay& ray, float tMax, float& tEntry) {
    float tNear = 0.0f;
    float tFar = tMax;
    for (int axis = 0; axis < 3; ++axis) {
        const float nearPlane = ray.negative[axis] ? box.hi[axis] : box.lo[axis];
        const float farPlane = ray.negative[axis] ? box.lo[axis] : box.hi[axis];
        const float tNearAxis = (nearPlane - ray.org[axis]) * ray.invDir[axis];
        const float tFarAxis = (farPlane - ray.org[axis]) * ray.invDir[axis] * kFarWidening;
        tNear = tNearAxis > tNear ? tNearAxis : tNear;
        tFar = tFarAxis < tFar ? tFarAxis : tFar;
    }
    tEntry = tNear;
    return tNear <= tFar;
}

// Depth first, nearer child first; the farther one waits on the stack with its
// entry distance, and is skipped on its turn if a closer hit has been found since.
// A node at level L has at most L - 1 deferred siblings, so depth entries suffice.
// visitLeaf(leaf) tests the leaf's primitives, shrinking tMax (the caller's variable,
// which it sees by reference) to each closer hit, and returns whether it found one;
// any-hit traversal stops at the first. The root's box must have been hit.
template <bool kAnyHit, class VisitLeaf>
bool traverseBinary(const BvhNode* nodes, const BoxRay& boxRay, const float& tMax, VisitLeaf&& visitLeaf) {
    struct Deferred {
        uint32_t node;
        float tEntry;
    };
    std::array<Deferred, kBvhMaxDepth> stack;
    size_t stackSize = 0;
    bool found = false;
    uint32_t nodeIndex = 0;
    for (;;) {
        const BvhNode& node = nodes[nodeIndex];
        if (node.isLeaf()) {
            if (visitLeaf(node)) {
                if (kAnyHit) return true;
                found = true;
            }
        } else {
            float tLeft, tRight;
            const bool hitLeft = hitBox(nodes[node.first].bounds, boxRay, cullDistance(tMax), tLeft);
            const bool hitRight = hitBox(nodes[node.first + 1].bounds, boxRay, cullDistance(tMax), tRight);
            if (hitLeft && hitRight) {
                const bool leftFirst = tLeft <= tRight;
                assert(stackSize < stack.size());
                stack[stackSize++] = leftFirst ? Deferred{node.first + 1, tRight} : Deferred{node.first, tLeft};
                nodeIndex = leftFirst ? node.first : node.first + 1;
                continue;
            }
            if (hitLeft || hitRight) {
                nodeIndex = hitLeft ? node.first : node.first + 1;
                continue;
            }
        }
        do {
            if (stackSize == 0) return found;
        } while (stack[--stackSize].tEntry > cullDistance(tMax));
        nodeIndex = stack[stackSize].node;
    }
}

}  // namespace rt
