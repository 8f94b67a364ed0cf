// The scalar binary BVH (AccelLayout::binary): a binned-SAH tree (bvh_build.h) over the
// scene's triangles and spheres, traversed near child first with an explicit stack.
#include <cassert>
#include <cmath>

#include "accel/binary_bvh.h"
#include "accel/binary_traverse.h"
#include "accel/bvh_build.h"
#include "accel/primitives.h"
#include "accel/slab_test.h"
#include "accel/sphere_test.h"
#include "accel/triangle_test.h"
#include "platform/timer.h"

namespace rt {
namespace {

struct TriangleVertices {
    Vec3 p0, p1, p2;
};

struct SphereShape {
    Vec3 center;
    float radius;
};

class BvhAccel final : public Accel {
public:
    explicit BvhAccel(const Scene& scene);

    AccelStats stats() const override { return stats_; }

private:
    bool closestHit(const Ray& ray, Hit& hit) const override {
        Hit closest;
        if (!traverse<false>(ray, ray.tMax, closest)) return false;
        hit = closest;
        return true;
    }

    // Open at tMax: a shadow ray aimed at a light's surface is not blocked by it.
    bool anyHit(const Ray& ray) const override {
        Hit unused;
        return traverse<true>(ray, openEnd(ray.tMax), unused);
    }

    template <bool kAnyHit>
    bool traverse(const Ray& ray, float tMax, Hit& closest) const;
    template <bool kAnyHit>
    bool intersectLeaf(const BvhNode& leaf, const Ray& ray, const WatertightRay& triangleRay,
                       float& tMax, Hit& closest) const;

    std::vector<BvhNode> nodes_;
    // Primitives in leaf order, triangles and spheres in separate arrays. A leaf
    // covers slots [first, end); trianglesBefore_[s] is the number of triangles in
    // the slots below s, so the leaf's triangles are triangles_[trianglesBefore_[first]
    // .. trianglesBefore_[end] - 1], and its spheres likewise with s - trianglesBefore_[s].
    std::vector<uint32_t> trianglesBefore_;
    std::vector<TriangleVertices> triangles_;
    std::vector<uint32_t> triangleIds_;  // scene primitive id of triangles_[i]
    std::vector<SphereShape> spheres_;
    std::vector<uint32_t> sphereIds_;
    AccelStats stats_;
};

BvhAccel::BvhAccel(const Scene& scene) {
    const platform::Timer timer;
    const size_t triangleCount = scene.triangles.size();
    Bvh bvh = buildBvh(collectPrimitives(scene));
    assert(bvh.depth <= kBvhMaxDepth);  // the traversal stack's size
    nodes_ = std::move(bvh.nodes);

    trianglesBefore_.reserve(bvh.primOrder.size() + 1);
    for (const uint32_t id : bvh.primOrder) {
        trianglesBefore_.push_back(static_cast<uint32_t>(triangles_.size()));
        if (id < triangleCount) {
            const Triangle& tri = scene.triangles[id];
            triangles_.push_back(TriangleVertices{scene.positions[tri.v[0]], scene.positions[tri.v[1]],
                                                  scene.positions[tri.v[2]]});
            triangleIds_.push_back(id);
        } else {
            const Sphere& sphere = scene.spheres[id - triangleCount];
            spheres_.push_back(SphereShape{sphere.center, sphere.radius});
            sphereIds_.push_back(id);
        }
    }
    trianglesBefore_.push_back(static_cast<uint32_t>(triangles_.size()));

    stats_.layout = accelLayoutName(AccelLayout::binary);
    stats_.nodes = nodes_.size();
    stats_.leaves = bvh.leafCount;
    stats_.depth = bvh.depth;
    stats_.sahCost = bvh.sahCost;
    stats_.bytes = nodes_.size() * sizeof(BvhNode) + trianglesBefore_.size() * sizeof(uint32_t) +
                   triangles_.size() * (sizeof(TriangleVertices) + sizeof(uint32_t)) +
                   spheres_.size() * (sizeof(SphereShape) + sizeof(uint32_t));
    stats_.buildSeconds = timer.seconds();
}

// Tests every primitive of a leaf; tMax shrinks to each closer hit. Any-hit
// returns at the first hit and leaves `closest` alone.
template <bool kAnyHit>
bool BvhAccel::intersectLeaf(const BvhNode& leaf, const Ray& ray, const WatertightRay& triangleRay,
                             float& tMax, Hit& closest) const {
    const uint32_t end = leaf.first + leaf.count;
    bool found = false;
    for (uint32_t i = trianglesBefore_[leaf.first]; i < trianglesBefore_[end]; ++i) {
        const TriangleVertices& tri = triangles_[i];
        TriangleHit triangleHit;
        if (!intersectTriangle(triangleRay, tri.p0, tri.p1, tri.p2, tMax, triangleHit)) continue;
        if (kAnyHit) return true;
        found = true;
        tMax = triangleHit.t;
        closest = Hit{triangleHit.t, triangleIds_[i], triangleHit.u, triangleHit.v};
    }
    for (uint32_t i = leaf.first - trianglesBefore_[leaf.first]; i < end - trianglesBefore_[end]; ++i) {
        float t;
        if (!intersectSphere(ray.org, ray.dir, spheres_[i].center, spheres_[i].radius, tMax, t)) continue;
        if (kAnyHit) return true;
        found = true;
        tMax = t;
        closest = Hit{t, sphereIds_[i], 0.0f, 0.0f};
    }
    return found;
}

// traverseBinary (accel/binary_traverse.h) with the leaves' triangles and spheres.
template <bool kAnyHit>
bool BvhAccel::traverse(const Ray& ray, float tMax, Hit& closest) const {
    if (nodes_.empty()) return false;
    const BoxRay boxRay(ray);
    float tEntry;
    if (!hitBox(nodes_[0].bounds, boxRay, cullDistance(tMax), tEntry)) return false;
    const WatertightRay triangleRay(ray.org, ray.dir);
    return traverseBinary<kAnyHit>(nodes_.data(), boxRay, tMax, [&](const BvhNode& leaf) {
        return intersectLeaf<kAnyHit>(leaf, ray, triangleRay, tMax, closest);
    });
}

}  // namespace

std::unique_ptr<Accel> buildBinaryBvh(const Scene& scene) { return std::make_unique<BvhAccel>(scene); }

}  // namespace rt
