#include "accel/instance_accel.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <optional>

#include "accel/binary_traverse.h"
#include "accel/bvh_build.h"
#include "core/spawn.h"
#include "platform/simd.h"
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
        closest.instance = kNothingYet;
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

    // The own primitives as a packet, then the top level lane by lane down to each
    // instance, where the lanes that reach it go on as one packet in its object space.
    PacketMask closestHitPacket(const RayPacket& rays, PacketMask active, HitPacket& hits) const override {
        const PacketMask found = own_ ? own_->intersectPacket(rays, active, hits) : 0;
        float tMax[kPacketSize];
        uint32_t current[kPacketSize];
        for (int lane = 0; lane < kPacketSize; ++lane) {
            const bool own = found >> lane & 1u;
            tMax[lane] = own ? hits.t[lane] : rays.tMax[lane];
            current[lane] = own ? 0 : kNothingYet;
        }
        return found | traversePacket<false>(rays, active, tMax, current, hits);
    }

    PacketMask anyHitPacket(const RayPacket& rays, PacketMask active) const override {
        const PacketMask blocked = own_ ? own_->occludedPacket(rays, active) : 0;
        float tMax[kPacketSize];
        uint32_t unusedInstance[kPacketSize];
        for (int lane = 0; lane < kPacketSize; ++lane) tMax[lane] = rays.tMax[lane];
        HitPacket unused;
        return blocked | traversePacket<true>(rays, active & ~blocked, tMax, unusedInstance, unused);
    }

    // Whether a hit at t of instance `instance` replaces the closest so far (at tMax, of
    // Hit::instance `current`, kNothingYet before the first): on a tie the smaller
    // instance (the own primitives: 0) stays, so the answer is the same in any visiting
    // order, single rays or packets.
    static constexpr uint32_t kNothingYet = 0xffffffffu;
    static bool replaces(float t, uint32_t instance, float tMax, uint32_t current) {
        return t < tMax || instance < current;
    }

    // One instance: the ray in its object space, t in the world ray's units.
    template <bool kAnyHit>
    static bool intersectPlaced(const Placed& p, const Ray& ray, float& tMax, Hit& closest) {
        const Ray local{p.toObject.point(ray.org), p.toObject.vector(ray.dir), tMax};
        if (kAnyHit) return p.accel->occluded(local);
        Hit hit;
        if (!p.accel->intersect(local, hit) || !replaces(hit.t, p.instance, tMax, closest.instance)) return false;
        hit.instance = p.instance;
        closest = hit;
        tMax = hit.t;
        return true;
    }

    // The lanes of `lanes` that go on into an instance, as one packet in its object space.
    template <bool kAnyHit>
    static PacketMask intersectPlacedPacket(const Placed& p, const RayPacket& rays, PacketMask lanes, float* tMax,
                                            uint32_t* current, HitPacket& hits) {
        RayPacket local;
        for (uint32_t bits = lanes; bits != 0; bits &= bits - 1) {
            const int lane = platform::lowestBit(bits);
            const Ray ray = rays.ray(lane);
            local.set(lane, Ray{p.toObject.point(ray.org), p.toObject.vector(ray.dir), tMax[lane]});
        }
        if (kAnyHit) return p.accel->occludedPacket(local, lanes);
        HitPacket localHits;
        PacketMask found = p.accel->intersectPacket(local, lanes, localHits);
        for (uint32_t bits = found; bits != 0; bits &= bits - 1) {
            const int lane = platform::lowestBit(bits);
            Hit hit = localHits.hit(lane);
            if (!replaces(hit.t, p.instance, tMax[lane], current[lane])) {
                found &= ~(1u << lane);
                continue;
            }
            hit.instance = p.instance;
            hits.set(lane, hit);
            tMax[lane] = hit.t;
            current[lane] = p.instance;
        }
        return found;
    }

    // The top level for a packet: a node is visited by the lanes whose rays meet its
    // box, the child that some lane enters first first. Returns the lanes that hit
    // (kAnyHit: that are occluded, each dropping out when it is).
    template <bool kAnyHit>
    PacketMask traversePacket(const RayPacket& rays, PacketMask active, float* tMax, uint32_t* current,
                              HitPacket& hits) const {
        if (nodes_.empty() || active == 0) return 0;
        std::optional<BoxRay> boxRays[kPacketSize];
        for (uint32_t bits = active; bits != 0; bits &= bits - 1) {
            const int lane = platform::lowestBit(bits);
            boxRays[lane].emplace(rays.ray(lane));
        }
        // The lanes of `lanes` whose rays meet node's box, and the nearest entry.
        const auto lanesIn = [&](const BvhNode& node, PacketMask lanes, float& nearest) {
            PacketMask in = 0;
            nearest = kInfinity;
            for (uint32_t bits = lanes; bits != 0; bits &= bits - 1) {
                const int lane = platform::lowestBit(bits);
                float tEntry;
                if (!hitBox(node.bounds, *boxRays[lane], cullDistance(tMax[lane]), tEntry)) continue;
                in |= 1u << lane;
                nearest = std::min(nearest, tEntry);
            }
            return in;
        };
        struct Deferred {
            uint32_t node;
            PacketMask lanes;
        };
        std::array<Deferred, kBvhMaxDepth + 1> stack;
        size_t stackSize = 0;
        float nearest;
        const PacketMask rootLanes = lanesIn(nodes_[0], active, nearest);
        if (rootLanes) stack[stackSize++] = Deferred{0, rootLanes};
        PacketMask result = 0;
        while (stackSize > 0) {
            const Deferred entry = stack[--stackSize];
            const PacketMask lanes = kAnyHit ? entry.lanes & ~result : entry.lanes;
            if (lanes == 0) continue;
            const BvhNode& node = nodes_[entry.node];
            if (node.isLeaf()) {
                for (uint32_t slot = node.first; slot < node.first + node.count; ++slot)
                    result |= intersectPlacedPacket<kAnyHit>(placed_[slot], rays, kAnyHit ? lanes & ~result : lanes,
                                                             tMax, current, hits);
                continue;
            }
            float nearLeft, nearRight;
            const PacketMask left = lanesIn(nodes_[node.first], lanes, nearLeft);
            const PacketMask right = lanesIn(nodes_[node.first + 1], lanes, nearRight);
            const bool leftFirst = nearLeft <= nearRight;
            assert(stackSize + 2 <= stack.size());
            const Deferred l{node.first, left}, r{node.first + 1, right};
            if (leftFirst ? right : left) stack[stackSize++] = leftFirst ? r : l;
            if (leftFirst ? left : right) stack[stackSize++] = leftFirst ? l : r;
        }
        return result;
    }

    // traverseBinary (accel/binary_traverse.h) over the instances' boxes.
    template <bool kAnyHit>
    bool traverse(const Ray& ray, float tMax, Hit& closest) const {
        const BoxRay boxRay(ray);
        float tEntry;
        if (nodes_.empty() || !hitBox(nodes_[0].bounds, boxRay, cullDistance(tMax), tEntry)) return false;
        return traverseBinary<kAnyHit>(nodes_.data(), boxRay, tMax, [&](const BvhNode& leaf) {
            bool found = false;
            for (uint32_t slot = leaf.first; slot < leaf.first + leaf.count; ++slot) {
                if (!intersectPlaced<kAnyHit>(placed_[slot], ray, tMax, closest)) continue;
                if (kAnyHit) return true;
                found = true;
            }
            return found;
        });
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
