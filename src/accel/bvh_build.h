// Binned-SAH BVH builder. It knows boxes and centroids, nothing else: it returns
// flat binary nodes plus a primitive permutation, and the caller reorders its own
// primitives (and may convert the nodes to a wider or quantized layout).
//
// Binning: Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies",
// IEEE Symposium on Interactive Ray Tracing 2007. Cost model: MacDonald & Booth,
// "Heuristics for ray tracing using space subdivision", The Visual Computer 1990.
#pragma once
#include <cstdint>
#include <vector>

#include "accel/aabb.h"
#include "accel/prim_ref.h"

namespace rt {

// The deepest tree buildBvh makes by default; traversal stacks are sized from it.
constexpr int kBvhMaxDepth = 64;

struct BvhBuildConfig {
    int binCount = 16;             // SAH candidate planes per axis are binCount - 1; 2..kMaxBins
    int maxLeafSize = 4;           // a node with more primitives is always split
    double traversalCost = 1.0;    // SAH cost of visiting an inner node ...
    double intersectionCost = 1.0; // ... relative to testing one primitive
    int maxDepth = kBvhMaxDepth;   // levels, root = 1; nodes near it get median splits
    // Inputs of more than twice this many primitives are built on the platform
    // threads: subtrees of at most max(parallelGrain, n / 64) primitives are tasks.
    int parallelGrain = 4096;

    static constexpr int kMaxBins = 32;
};

// Inner node: count == 0, children at first and first + 1 (siblings are adjacent,
// so a traversal fetches both boxes together). Leaf: count > 0 primitives at
// slots first .. first + count - 1 of Bvh::primOrder.
struct BvhNode {
    Aabb bounds;
    uint32_t first = 0;
    uint32_t count = 0;

    bool isLeaf() const { return count != 0; }
};

struct Bvh {
    std::vector<BvhNode> nodes;      // nodes[0] is the root; empty when there are no primitives
    std::vector<uint32_t> primOrder; // slot -> id of the primitive stored there
    size_t leafCount = 0;
    int depth = 0;                   // levels on the longest root-to-leaf path (root alone: 1)
    // Expected cost of a ray that hits the root box: sum over nodes of
    // area(node) / area(root) times traversalCost (inner) or intersectionCost *
    // count (leaf). When the root box has no area every ratio counts as 1.
    double sahCost = 0.0;
};

// The tree over refs (consumed: freed before the nodes are finished), primOrder
// holding their ids. The boxes and centroids must be finite. The same refs in the
// same order always give the same tree, whatever the thread count
// (platform::threadCount()); ids only break ties, so ids that rise with the refs'
// order give the tree of ids 0, 1, 2, ... with each id mapped.
// Leaves hold at most config.maxLeafSize primitives and the depth never exceeds
// config.maxDepth (asserted to be reachable: about log2(n / maxLeafSize) + 1).
Bvh buildBvh(std::vector<PrimRef> refs, const BvhBuildConfig& config = {});

// The same with primitive i described by primBounds[i] and centroids[i], and id i.
Bvh buildBvh(const std::vector<Aabb>& primBounds, const std::vector<Vec3>& centroids,
             const BvhBuildConfig& config = {});

}  // namespace rt
