// Collapsing the binary SAH tree into wide nodes, the layout-independent step:
// each wide node takes a binary node's children and keeps replacing the one of
// largest surface area by its own two children while they fit (Wald, Benthin &
// Boulos 2008, sec. 3; Dammertz et al. 2008). A subtree of few enough primitives
// becomes a leaf whole: its triangles one SIMD block, its spheres one sphere leaf.
#pragma once
#include <cstddef>
#include <vector>

#include "accel/bvh_build.h"
#include "accel/wide_node.h"
#include "scene/scene.h"

namespace rt {

struct WideBvhConfig {
    // The binary tree to collapse. Its leaves must fit a wide leaf
    // (binary.maxLeafSize <= maxLeafPrimitives).
    BvhBuildConfig binary;
    // A subtree with at most this many triangles and at most this many spheres is
    // one leaf (or two: triangles and spheres apart). 1..kWideWidth.
    int maxLeafPrimitives = kWideWidth;
    // The collapse's leaf decision (a SAH over the wide tree): a subtree that fits a
    // leaf becomes one unless splitting it is cheaper, where a leaf costs its area
    // times blockCost per triangle block (one SIMD test, whatever the lanes in use)
    // plus sphereCost per sphere, and a binary inner node kept as a split costs its
    // area times innerCost (its share of a wide node test).
    double blockCost = 1.0;
    double sphereCost = 0.25;
    double innerCost = 0.3;
    // In scenes of at most smallScene primitives a leaf also costs triangleCost per
    // triangle. There the leaf boxes overlap a lot (a room's walls: one leaf of them
    // spans the room), and the SAH's hit probabilities miss that near-to-far order
    // culls the far small leaves after the first hit; memory is no concern. On the
    // meshes the same charge makes leaves of 2 triangles and loses 30-40% (bunny,
    // bench/README.md "Ray kernels").
    double triangleCost = 0.3;
    size_t smallScene = static_cast<size_t>(kWideWidth) * kWideWidth;
};

struct WideTree {
    std::vector<WideBuildNode> nodes;  // nodes[0] is the root; empty when there are no primitives
    std::vector<TriangleBlock> blocks;
    std::vector<WideSphere> spheres;
    size_t leaves = 0;
    int depth = 0;         // levels on the longest root-to-leaf path, the leaf counted (root leaf: 2)
    double sahCost = 0.0;  // of the binary tree
};

WideTree buildWideTree(const Scene& scene, const WideBvhConfig& config);

}  // namespace rt
