#include "accel/wide_build.h"

#include <algorithm>
#include <cassert>
#include <utility>

#include "accel/primitives.h"

namespace rt {
namespace {

// A binary node the collapse reads: an inner node outside every leaf subtree, or the
// root of a leaf subtree. The nodes inside leaf subtrees are not kept (over 80% of
// them on a mesh), so the binary tree is freed before the wide tree's blocks exist.
struct PlanNode {
    Aabb bounds;
    uint32_t first = 0;  // inner: its left child here (the right one at first + 1); leaf: its first primOrder slot
    uint8_t triangles = 0, spheres = 0;  // of a leaf subtree (at most maxLeafPrimitives each)
    bool leaf = false;   // becomes one wide leaf (or two: triangles and spheres apart)
};

bool isTriangle(const Scene& scene, uint32_t id) { return id < scene.triangles.size(); }

// The collapse's leaf decisions, bottom up over the binary tree, and the nodes they
// leave, root first.
std::vector<PlanNode> planCollapse(const Scene& scene, const Bvh& bvh, const WideBvhConfig& config) {
    struct Subtree {
        uint32_t first = 0;  // slots [first, first + triangles + spheres) of primOrder
        uint32_t triangles = 0, spheres = 0;
        bool leaf = false;
        double cost = 0.0;  // the subtree's wide SAH cost, area-weighted (not divided by any area)
    };
    const uint32_t maxLeaf = static_cast<uint32_t>(config.maxLeafPrimitives);
    const double triangleCost = bvh.primOrder.size() <= config.smallScene ? config.triangleCost : 0.0;
    std::vector<Subtree> subtrees(bvh.nodes.size());
    // Children come after their parent in bvh.nodes, so one backward pass sums the
    // subtrees and makes the leaf decisions bottom up. A subtree's slots are
    // contiguous (the builder partitions in place).
    for (size_t i = bvh.nodes.size(); i-- > 0;) {
        const BvhNode& node = bvh.nodes[i];
        Subtree& s = subtrees[i];
        double splitCost = 0.0;
        if (node.isLeaf()) {
            s.first = node.first;
            for (uint32_t slot = node.first; slot < node.first + node.count; ++slot) {
                ++(isTriangle(scene, bvh.primOrder[slot]) ? s.triangles : s.spheres);
            }
        } else {
            const Subtree& left = subtrees[node.first];
            const Subtree& right = subtrees[node.first + 1];
            s.first = std::min(left.first, right.first);
            s.triangles = left.triangles + right.triangles;
            s.spheres = left.spheres + right.spheres;
            splitCost = config.innerCost * node.bounds.halfArea() + left.cost + right.cost;
        }
        const bool fits = s.triangles <= maxLeaf && s.spheres <= maxLeaf;
        const double leafCost =
            node.bounds.halfArea() * (config.blockCost * (s.triangles > 0) + triangleCost * s.triangles +
                                      config.sphereCost * s.spheres);
        // A binary leaf always fits (binary.maxLeafSize <= maxLeafPrimitives).
        s.leaf = fits && (node.isLeaf() || leafCost <= splitCost);
        s.cost = s.leaf ? leafCost : splitCost;
    }

    // Down from the root, each inner node's children side by side.
    std::vector<PlanNode> plan(1);
    std::vector<std::pair<uint32_t, uint32_t>> pending{{0, 0}};  // (binary node, plan node)
    while (!pending.empty()) {
        const auto [b, p] = pending.back();
        pending.pop_back();
        const Subtree& s = subtrees[b];
        plan[p].bounds = bvh.nodes[b].bounds;
        plan[p].leaf = s.leaf;
        if (s.leaf) {
            plan[p].first = s.first;
            plan[p].triangles = static_cast<uint8_t>(s.triangles);
            plan[p].spheres = static_cast<uint8_t>(s.spheres);
            continue;
        }
        const uint32_t left = static_cast<uint32_t>(plan.size());
        plan[p].first = left;
        plan.resize(plan.size() + 2);
        pending.push_back({bvh.nodes[b].first, left});
        pending.push_back({bvh.nodes[b].first + 1, left + 1});
    }
    return plan;
}

// The wide nodes and leaves of a plan.
class Collapser {
public:
    Collapser(const Scene& scene, const std::vector<PlanNode>& plan, const std::vector<uint32_t>& primOrder,
              WideTree& tree)
        : scene_(scene), plan_(plan), primOrder_(primOrder), tree_(tree) {}

    // The wide node holding plan node p's subtree (p itself when p is a leaf
    // subtree); returns its index. level: the wide node's, root = 1.
    uint32_t emitNode(uint32_t p, int level);

private:
    bool isLeaf(uint32_t p) const { return plan_[p].leaf; }
    // Child slots p takes in a wide node: a leaf one per primitive kind, an inner node one.
    int slotsOf(uint32_t p) const { return isLeaf(p) ? (plan_[p].triangles > 0) + (plan_[p].spheres > 0) : 1; }
    void emitLeaves(uint32_t p, WideBuildNode& node);

    const Scene& scene_;
    const std::vector<PlanNode>& plan_;
    const std::vector<uint32_t>& primOrder_;
    WideTree& tree_;
};

uint32_t Collapser::emitNode(uint32_t p, int level) {
    // Open plan nodes, at most one wide slot each until expanded.
    uint32_t open[kWideWidth];
    int openCount = 1;
    open[0] = p;
    int slots = slotsOf(p);
    for (;;) {
        int best = -1;
        double bestArea = -1.0;
        for (int i = 0; i < openCount; ++i) {
            const uint32_t candidate = open[i];
            if (isLeaf(candidate)) continue;
            const uint32_t left = plan_[candidate].first;
            if (slots - 1 + slotsOf(left) + slotsOf(left + 1) > kWideWidth) continue;
            const double area = plan_[candidate].bounds.halfArea();
            if (area > bestArea) {
                best = i;
                bestArea = area;
            }
        }
        if (best < 0) break;
        const uint32_t left = plan_[open[best]].first;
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
            node.bounds[node.count] = plan_[open[i]].bounds;
            node.child[node.count++] = ChildRef::inner(child);
        }
    }
    assert(node.count == slots && node.count <= kWideWidth);
    tree_.nodes[index] = node;
    return index;
}

void Collapser::emitLeaves(uint32_t p, WideBuildNode& node) {
    const PlanNode& s = plan_[p];
    const uint32_t end = s.first + s.triangles + s.spheres;
    if (s.triangles > 0) {
        assert(tree_.blocks.size() <= ChildRef::kMaxLeafIndex);
        uint32_t ids[kWideWidth];
        int count = 0;
        Aabb bounds;
        for (uint32_t slot = s.first; slot < end; ++slot) {
            const uint32_t id = primOrder_[slot];
            if (!isTriangle(scene_, id)) continue;
            bounds.extend(primitiveBounds(scene_, id));
            ids[count++] = id;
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
            const uint32_t id = primOrder_[slot];
            if (isTriangle(scene_, id)) continue;
            bounds.extend(primitiveBounds(scene_, id));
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
    Bvh bvh = buildBvh(collectPrimitives(scene), config.binary);
    WideTree tree;
    tree.sahCost = bvh.sahCost;
    if (bvh.nodes.empty()) return tree;
    const std::vector<PlanNode> plan = planCollapse(scene, bvh, config);
    std::vector<BvhNode>().swap(bvh.nodes);
    // Each wide node but the root's is made from a different inner plan node; each
    // leaf subtree with triangles makes one triangle block. Reserved up front, as a
    // block is 640 bytes and growing by doubling would copy them all and touch twice
    // the pages. (Inner plan nodes count no spheres.)
    size_t innerNodes = 0, blocks = 0, spheres = 0;
    for (const PlanNode& node : plan) {
        innerNodes += !node.leaf;
        blocks += node.leaf && node.triangles > 0;
        spheres += node.spheres;
    }
    tree.nodes.reserve(innerNodes + 1);
    tree.blocks.reserve(blocks);
    tree.spheres.reserve(spheres);
    Collapser(scene, plan, bvh.primOrder, tree).emitNode(0, 1);
    assert(tree.blocks.size() == tree.blocks.capacity());
    // Each wide level replaces at least one binary level.
    assert(tree.depth <= bvh.depth + 1);
    return tree;
}

}  // namespace rt
