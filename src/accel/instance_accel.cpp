#include "accel/instance_accel.h"

#include <array>
#include <cassert>

#include "accel/box_ray.h"
#include "accel/bvh_build.h"
#include "core/spawn.h"
#include "platform/timer.h"
#include "scene/recenter.h"

namespace rt {
namespace {

// The world box of an object-space box: its corners through the transform in double,
// rounded outward, then widened for the rounding of the object-space rays (their
// origins err by a few ulps of the coordinates, their points by as much again), so a
// ray that hits the prototype in object space never misses the box in world space.
Aabb worldBox(const Aabb& object, const Affine& toWorld) {
    DVec3 lo(kInfinity), hi(-kInfinity);
    const glm::dmat3 m(toWorld.linear);
    for (int corner = 0; corner < 8; ++corner) {
        const DVec3 p((corner & 1) ? object.hi.x : object.lo.x, (corner & 2) ? object.hi.y : object.lo.y,
                      (corner & 4) ? object.hi.z : object.lo.z);
        const DVec3 q = m * p + DVec3(toWorld.translation);
        lo = glm::min(lo, q);
        hi = glm::max(hi, q);
    }
    const DVec3 pad = double(errorGamma(16)) * (glm::abs(lo) + glm::abs(hi)) + 0x1p-16 * (hi - lo);
    Aabb box;
    for (int axis = 0; axis < 3; ++axis) {
        box.lo[axis] = nextFloatDown(float(lo[axis] - pad[axis]));
        box.hi[axis] = nextFloatUp(float(hi[axis] + pad[axis]));
    }
    return box;
}

class InstanceAccel final : public Accel {
public:
    InstanceAccel(const Scene& scene, AccelLayout layout) {
        const platform::Timer timer;
        if (scene.primitiveCount() > 0) own_ = buildFlatAccel(scene, layout);
        prototypes_.resize(scene.prototypes.size());
        std::vector<Aabb> objectBoxes(scene.prototypes.size());
        std::vector<Aabb> boxes;
        std::vector<Vec3> centroids;
        std::vector<uint32_t> placedIndex;  // instance index of boxes[i]
        for (uint32_t i = 0; i < scene.instances.size(); ++i) {
            const Instance& instance = scene.instances[i];
            const uint32_t p = instance.prototype;
            if (!prototypes_[p]) {
                prototypes_[p] = buildFlatAccel(*scene.prototypes[p], layout);
                geometryBounds(*scene.prototypes[p], objectBoxes[p].lo, objectBoxes[p].hi);
            }
            if (objectBoxes[p].isEmpty()) continue;  // a prototype of degenerate triangles only
            boxes.push_back(worldBox(objectBoxes[p], instance.toWorld));
            centroids.push_back(boxes.back().center());
            placedIndex.push_back(i);
        }
        // An instance costs a transform and a whole traversal: leaves of one.
        BvhBuildConfig config;
        config.maxLeafSize = 1;
        Bvh top = buildBvh(boxes, centroids, config);
        assert(top.depth <= kBvhMaxDepth);  // the traversal stack's size
        nodes_ = std::move(top.nodes);
        for (const uint32_t slot : top.primOrder) {
            const Instance& instance = scene.instances[placedIndex[slot]];
            placed_.push_back(Placed{instance.toObject, prototypes_[instance.prototype].get(), placedIndex[slot] + 1});
        }

        stats_ = own_ ? own_->stats() : prototypes_[scene.instances[0].prototype]->stats();
        stats_.nodes = nodes_.size();
        stats_.leaves = top.leafCount;
        stats_.depth = top.depth;
        stats_.sahCost = top.sahCost;
        stats_.bytes = nodes_.size() * sizeof(BvhNode) + placed_.size() * sizeof(Placed);
        int deepest = 0;
        for (const std::unique_ptr<Accel>& a : prototypes_) {
            if (!a) continue;
            addCounts(a->stats());
            deepest = std::max(deepest, a->stats().depth);
        }
        stats_.depth += deepest;
        if (own_) addCounts(own_->stats());
        stats_.buildSeconds = timer.seconds();
    }

    AccelStats stats() const override { return stats_; }

private:
    struct Placed {
        Affine toObject;
        const Accel* accel;
        uint32_t instance;  // Hit::instance
    };

    void addCounts(const AccelStats& s) {
        stats_.nodes += s.nodes;
        stats_.leaves += s.leaves;
        stats_.bytes += s.bytes;
    }

    bool closestHit(const Ray& ray, Hit& hit) const override {
        Hit closest;
        bool found = own_ && own_->intersect(ray, closest);
        found = traverse<false>(ray, found ? closest.t : ray.tMax, closest) || found;
        if (found) hit = closest;
        return found;
    }

    // The layouts' occluded() is open at tMax; the top level's box tests are closed,
    // which only visits a few more boxes.
    bool anyHit(const Ray& ray) const override {
        Hit unused;
        return (own_ && own_->occluded(ray)) || traverse<true>(ray, ray.tMax, unused);
    }

    // One instance: the ray in its object space, t in the world ray's units.
    template <bool kAnyHit>
    static bool intersectPlaced(const Placed& p, const Ray& ray, float& tMax, Hit& closest) {
        const Ray local{p.toObject.point(ray.org), p.toObject.vector(ray.dir), tMax};
        if (kAnyHit) return p.accel->occluded(local);
        Hit hit;
        if (!p.accel->intersect(local, hit)) return false;
        hit.instance = p.instance;
        closest = hit;
        tMax = hit.t;
        return true;
    }

    // The binary BVH's traversal (accel/bvh.cpp): depth first, nearer child first, the
    // farther one deferred with its entry distance.
    template <bool kAnyHit>
    bool traverse(const Ray& ray, float tMax, Hit& closest) const {
        const BoxRay boxRay(ray);
        float tEntry;
        if (nodes_.empty() || !hitBox(nodes_[0].bounds, boxRay, cullDistance(tMax), tEntry)) return false;
        struct Deferred {
            uint32_t node;
            float tEntry;
        };
        std::array<Deferred, kBvhMaxDepth> stack;
        size_t stackSize = 0;
        bool found = false;
        uint32_t nodeIndex = 0;
        for (;;) {
            const BvhNode& node = nodes_[nodeIndex];
            if (node.isLeaf()) {
                for (uint32_t slot = node.first; slot < node.first + node.count; ++slot) {
                    if (!intersectPlaced<kAnyHit>(placed_[slot], ray, tMax, closest)) continue;
                    if (kAnyHit) return true;
                    found = true;
                }
            } else {
                float tLeft, tRight;
                const bool hitLeft = hitBox(nodes_[node.first].bounds, boxRay, cullDistance(tMax), tLeft);
                const bool hitRight = hitBox(nodes_[node.first + 1].bounds, boxRay, cullDistance(tMax), tRight);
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

    std::unique_ptr<Accel> own_;  // the scene's own primitives; null when it has none
    std::vector<std::unique_ptr<Accel>> prototypes_;  // null for prototypes no instance places
    std::vector<BvhNode> nodes_;  // over the instances' world boxes
    std::vector<Placed> placed_;  // in the top tree's slot order
    AccelStats stats_;
};

}  // namespace

std::unique_ptr<Accel> buildInstanceAccel(const Scene& scene, AccelLayout layout) {
    return std::make_unique<InstanceAccel>(scene, layout);
}

}  // namespace rt
