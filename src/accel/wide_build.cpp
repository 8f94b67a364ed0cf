#include "accel/wide_build.h"

#include <algorithm>
#include <cassert>

#include "accel/primitives.h"

namespace rt {
namespace {

class Collapser {
public:
    Collapser(const Scene& scene, const AccelPrimitives& prims, const Bvh& bvh, const WideBvhConfig& config,
              WideTree& tree)
        : scene_(scene), prims_(prims), bvh_(bvh), maxLeaf_(static_cast<uint32_t>(config.maxLeafPrimitives)),
          tree_(tree), subtrees_(bvh.nodes.size()) {
        const double triangleCost = prims.ids.size() <= config.smallScene ? config.triangleCost : 0.0;
        // Children come after their parent in bvh.nodes, so one backward pass sums
        // the subtrees and makes the leaf decisions bottom up. A subtree's slots are
        // contiguous (the builder partitions in place).
        for (size_t i = bvh.nodes.size(); i-- > 0;) {
            const BvhNode& node = bvh.nodes[i];
            Subtree& s = subtrees_[i];
            double splitCost = 0.0;
            if (node.isLeaf()) {
                s.first = node.first;
                for (uint32_t slot = node.first; slot < node.first + node.count; ++slot) {
                    ++(isTriangle(slot) ? s.triangles : s.spheres);
                }
            } else {
                const Subtree& left = subtrees_[node.first];
                const Subtree& right = subtrees_[node.first + 1];
                s.first = std::min(left.first, right.first);
                s.triangles = left.triangles + right.triangles;
                s.spheres = left.spheres + right.spheres;
                splitCost = config.innerCost * node.bounds.halfArea() + left.cost + right.cost;
            }
            const bool fits = s.triangles <= maxLeaf_ && s.spheres <= maxLeaf_;
            const double leafCost =
                node.bounds.halfArea() * (config.blockCost * (s.triangles > 0) + triangleCost * s.triangles +
                                          config.sphereCost * s.spheres);
            // A binary leaf always fits (binary.maxLeafSize <= maxLeafPrimitives).
            s.leaf = fits && (node.isLeaf() || leafCost <= splitCost);
            s.cost = s.leaf ? leafCost : splitCost;
        }
    }

    // The triangle blocks emitNode(0) will make: one per leaf subtree with triangles
    // that is not inside another leaf subtree. Reserved up front, as a block is 640
    // bytes and growing by doubling would copy them all and touch twice the pages.
    size_t triangleBlockCount() const {
        // Parents come before their children in bvh.nodes: one forward pass marks the
        // nodes emitNode(0) reaches (every inner subtree's children).
        std::vector<bool> reached(bvh_.nodes.size(), false);
        reached[0] = true;
        size_t count = 0;
        for (size_t i = 0; i < bvh_.nodes.size(); ++i) {
            if (!reached[i]) continue;
            if (subtrees_[i].leaf) {
                count += subtrees_[i].triangles > 0;
            } else {
                reached[bvh_.nodes[i].first] = reached[bvh_.nodes[i].first + 1] = true;
            }
        }
        return count;
    }

    // The wide node holding binary node b's subtree (b itself when b is a leaf
    // subtree); returns its index. level: the wide node's, root = 1.
    uint32_t emitNode(uint32_t b, int level);

private:
    struct Subtree {
        uint32_t first = 0;  // slots [first, first + triangles + spheres) of primOrder
        uint32_t triangles = 0, spheres = 0;
        bool leaf = false;  // becomes one wide leaf (or two: triangles and spheres apart)
        double cost = 0.0;  // the subtree's wide SAH cost, area-weighted (not divided by any area)
    };

    bool isTriangle(uint32_t slot) const { return prims_.ids[bvh_.primOrder[slot]] < scene_.triangles.size(); }
    bool isLeaf(uint32_t b) const { return subtrees_[b].leaf; }
    // Child slots b takes in a wide node: a leaf one per primitive kind, an inner node one.
    int slotsOf(uint32_t b) const {
        return isLeaf(b) ? (subtrees_[b].triangles > 0) + (subtrees_[b].spheres > 0) : 1;
    }
    void emitLeaves(uint32_t b, WideBuildNode& node);

    const Scene& scene_;
    const AccelPrimitives& prims_;
    const Bvh& bvh_;
    const uint32_t maxLeaf_;
    WideTree& tree_;
    std::vector<Subtree> subtrees_;
};

uint32_t Collapser::emitNode(uint32_t b, int level) {
    // Open binary nodes, at most one wide slot each until expanded.
    uint32_t open[kWideWidth];
    int openCount = 1;
    open[0] = b;
    int slots = slotsOf(b);
    for (;;) {
        int best = -1;
        double bestArea = -1.0;
        for (int i = 0; i < openCount; ++i) {
            const uint32_t candidate = open[i];
            if (isLeaf(candidate)) continue;
            const uint32_t left = bvh_.nodes[candidate].first;
            if (slots - 1 + slotsOf(left) + slotsOf(left + 1) > kWideWidth) continue;
            const double area = bvh_.nodes[candidate].bounds.halfArea();
            if (area > bestArea) {
                best = i;
                bestArea = area;
            }
        }
        if (best < 0) break;
        const uint32_t left = bvh_.nodes[open[best]].first;
        slots += slotsOf(left) + slotsOf(left + 1) - 1;
        open[best] = left;
        open[openCount++] = left + 1;
    }

    const uint32_t index = static_cast<uint32_t>(tree_.nodes.size());
    tree_.nodes.emplace_back();
    WideBuildNode node;
    for (int i = 0; i < openCount; ++i) {
        if (isLeaf(open[i])) {
            emitLeaves(open[i], node);
            tree_.depth = std::max(tree_.depth, level + 1);
        } else {
            const uint32_t child = emitNode(open[i], level + 1);
            node.bounds[node.count] = bvh_.nodes[open[i]].bounds;
            node.child[node.count++] = ChildRef::inner(child);
        }
    }
    assert(node.count == slots && node.count <= kWideWidth);
    tree_.nodes[index] = node;
    return index;
}

void Collapser::emitLeaves(uint32_t b, WideBuildNode& node) {
    const Subtree& s = subtrees_[b];
    const uint32_t end = s.first + s.triangles + s.spheres;
    if (s.triangles > 0) {
        assert(tree_.blocks.size() <= ChildRef::kMaxLeafIndex);
        uint32_t ids[kWideWidth];
        int count = 0;
        Aabb bounds;
        for (uint32_t slot = s.first; slot < end; ++slot) {
            if (!isTriangle(slot)) continue;
            bounds.extend(prims_.bounds[bvh_.primOrder[slot]]);
            ids[count++] = prims_.ids[bvh_.primOrder[slot]];
        }
        // The last triangle fills the spare lanes too.
        TriangleBlock block;
        for (int lane = 0; lane < kWideWidth; ++lane) {
            const uint32_t id = ids[std::min(lane, count - 1)];
            const Triangle& tri = scene_.triangles[id];
            for (int vertex = 0; vertex < 3; ++vertex) {
                for (int axis = 0; axis < 3; ++axis) block.v[vertex][axis][lane] = scene_.positions[tri.v[vertex]][axis];
            }
            block.prim[lane] = id;
        }
        node.bounds[node.count] = bounds;
        node.child[node.count++] = ChildRef::triangles(static_cast<uint32_t>(tree_.blocks.size()), count);
        tree_.blocks.push_back(block);
        ++tree_.leaves;
    }
    if (s.spheres > 0) {
        assert(tree_.spheres.size() + s.spheres <= ChildRef::kMaxLeafIndex);
        const uint32_t first = static_cast<uint32_t>(tree_.spheres.size());
        Aabb bounds;
        for (uint32_t slot = s.first; slot < end; ++slot) {
            if (isTriangle(slot)) continue;
            bounds.extend(prims_.bounds[bvh_.primOrder[slot]]);
            const uint32_t id = prims_.ids[bvh_.primOrder[slot]];
            const Sphere& sphere = scene_.spheres[id - scene_.triangles.size()];
            tree_.spheres.push_back(WideSphere{sphere.center, sphere.radius, id});
        }
        node.bounds[node.count] = bounds;
        node.child[node.count++] = ChildRef::spheres(first, static_cast<int>(s.spheres));
        ++tree_.leaves;
    }
}

}  // namespace

WideTree buildWideTree(const Scene& scene, const WideBvhConfig& config) {
    assert(config.maxLeafPrimitives >= 1 && config.maxLeafPrimitives <= kWideWidth);
    assert(config.binary.maxLeafSize <= config.maxLeafPrimitives);
    const AccelPrimitives prims = collectPrimitives(scene);
    const Bvh bvh = buildBvh(prims.bounds, prims.centroids, config.binary);
    WideTree tree;
    tree.sahCost = bvh.sahCost;
    if (bvh.nodes.empty()) return tree;
    tree.nodes.reserve(bvh.nodes.size() / 2 + 1);
    Collapser collapser(scene, prims, bvh, config, tree);
    tree.blocks.reserve(collapser.triangleBlockCount());
    collapser.emitNode(0, 1);
    assert(tree.blocks.size() == tree.blocks.capacity());
    // Each wide level replaces at least one binary level.
    assert(tree.depth <= bvh.depth + 1);
    return tree;
}

}  // namespace rt
