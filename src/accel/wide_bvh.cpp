#include "accel/wide_bvh.h"

#include <cassert>
#include <cmath>
#include <vector>

#include "accel/packet_traverse.h"
#include "accel/wide_traverse.h"
#include "platform/timer.h"

namespace rt {
namespace {

template <class Node>
class WideBvh final : public Accel {
public:
    WideBvh(const Scene& scene, const WideBvhConfig& config, const char* layoutName) {
        const platform::Timer timer;
        WideTree tree = buildWideTree(scene, config);
        nodes_.reserve(tree.nodes.size());
        for (const WideBuildNode& node : tree.nodes) nodes_.emplace_back(node);
        if (tree.nodes.size() == 1 && tree.nodes[0].count == 1) root_ = tree.nodes[0].child[0];
        blocks_ = std::move(tree.blocks);
        spheres_ = std::move(tree.spheres);
        assert(tree.nodes.empty() || wideStackEntries(tree.depth) <= kWideStackCapacity);
        stats_.layout = layoutName;
        stats_.width = kWideWidth;
        stats_.nodes = nodes_.size();
        stats_.leaves = tree.leaves;
        stats_.depth = tree.depth;
        stats_.sahCost = tree.sahCost;
        stats_.bytes = nodes_.size() * sizeof(Node) + blocks_.size() * sizeof(TriangleBlock) +
                       spheres_.size() * sizeof(WideSphere);
        stats_.buildSeconds = timer.seconds();
    }

    AccelStats stats() const override { return stats_; }

private:
    bool closestHit(const Ray& ray, Hit& hit) const override {
        Hit closest;
        if (!traverseWide<Node, false>(view(), ray, ray.tMax, closest)) return false;
        hit = closest;
        return true;
    }

    // Open at tMax: a shadow ray aimed at a light's surface is not blocked by it.
    bool anyHit(const Ray& ray) const override {
        Hit unused;
        return traverseWide<Node, true>(view(), ray, openEnd(ray.tMax), unused);
    }

    PacketMask closestHitPacket(const RayPacket& rays, PacketMask active, HitPacket& hits) const override {
        return tracePacket<Node, false>(view(), rays, active, &hits);
    }

    PacketMask anyHitPacket(const RayPacket& rays, PacketMask active) const override {
        return tracePacket<Node, true>(view(), rays, active, nullptr);
    }

    WideBvhView<Node> view() const {
        return WideBvhView<Node>{nodes_.empty() ? nullptr : nodes_.data(), blocks_.data(), spheres_.data(),
                                 !blocks_.empty(), root_};
    }

    std::vector<Node> nodes_;  // 64-byte aligned: C++17 allocates over-aligned types aligned
    std::vector<TriangleBlock> blocks_;
    std::vector<WideSphere> spheres_;
    ChildRef root_ = ChildRef::inner(0);
    AccelStats stats_;
};

}  // namespace

std::unique_ptr<Accel> buildWideBvh(const Scene& scene, WideNodeKind kind, const WideBvhConfig& config) {
    if (kind == WideNodeKind::quantizedBoxes) {
        return std::make_unique<WideBvh<QuantizedNode>>(scene, config, accelLayoutName(AccelLayout::wideQuantized));
    }
    return std::make_unique<WideBvh<FloatNode>>(scene, config, accelLayoutName(AccelLayout::wideFloat));
}

}  // namespace rt
