#include "accel/bvh_build.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <numeric>

#include "platform/threads.h"

namespace rt {
namespace {

constexpr int kMaxBins = BvhBuildConfig::kMaxBins;

// How many levels a node of `count` primitives needs below it when every split
// halves it (the median split). A node keeps this much depth in reserve.
int medianSplitLevels(uint32_t count, int maxLeafSize) {
    int levels = 0;
    for (; count > static_cast<uint32_t>(maxLeafSize); count = (count + 1) / 2) ++levels;
    return levels;
}

// The centroid -> bin map along one axis: k = floor(K (c - cmin) / (cmax - cmin)),
// clamped to K - 1 where Wald 2007 scales by K (1 - eps). The builder partitions
// with the same map it binned with, so every primitive goes to the side its bin
// was counted on.
struct AxisBinning {
    float origin = 0.0f;
    float scale = 0.0f;  // 0: the axis cannot be binned (all centroids in one plane)
    int binCount = 0;

    AxisBinning(const Aabb& centroidBounds, int axis, int bins) : binCount(bins) {
        const float extent = centroidBounds.hi[axis] - centroidBounds.lo[axis];
        const float s = static_cast<float>(bins) / extent;
        // A zero, overflowed or subnormal extent gives no usable (finite, positive) scale.
        if (extent > 0.0f && std::isfinite(extent) && std::isfinite(s)) {
            origin = centroidBounds.lo[axis];
            scale = s;
        }
    }
    bool usable() const { return scale > 0.0f; }
    int binOf(float c) const { return std::min(static_cast<int>((c - origin) * scale), binCount - 1); }
};

// Primitives whose centroid bin along `axis` is below `bin` go left.
struct SahSplit {
    int axis = -1;
    int bin = 0;
    double cost = 0.0;  // traversal + intersection cost, times the node's half area
    Aabb left, right;   // the two sides' boxes, unions of their bins' (so no pass over them)
    bool valid() const { return axis >= 0; }
};

struct Bin {
    Aabb bounds;
    uint32_t count = 0;
};

class Builder {
public:
    Builder(const std::vector<Aabb>& primBounds, const std::vector<Vec3>& centroids,
            const BvhBuildConfig& config)
        : primBounds_(primBounds), centroids_(centroids), config_(config) {}

    Bvh build();

private:
    struct Task {
        uint32_t node;
        uint32_t begin, end;  // slots of primOrder
        int level;            // root = 1
        // Of the primitives in the slots: computed by the parent's split, not by a pass per node.
        Aabb bounds, centroidBounds;
    };
    // What a (sub)tree adds to the Bvh's totals; summed in a fixed order.
    struct Totals {
        size_t leafCount = 0;
        int depth = 0;
        double areaWeightedCost = 0.0;  // sum of cost * area; divided by the root's area at the end
        double unweightedCost = 0.0;    // the same with every area ratio 1
    };

    // Builds the subtree of `root` into nodes (root.node already there), primitives
    // in primOrder. Nodes of at most deferBelow primitives (0: none) are not split
    // but appended to `deferred`, in depth-first order.
    void buildSubtree(const Task& root, std::vector<uint32_t>& primOrder, std::vector<BvhNode>& nodes,
                      Totals& totals, uint32_t deferBelow, std::vector<Task>* deferred) const;

    SahSplit findSahSplit(const uint32_t* prims, uint32_t count,
                          const std::array<AxisBinning, 3>& binnings, double nodeArea) const;
    uint32_t* medianSplit(uint32_t* begin, uint32_t* end, const Aabb& centroidBounds) const;
    // The boxes of the primitives and of their centroids in [begin, end).
    void boundsOf(const uint32_t* begin, const uint32_t* end, Aabb& bounds, Aabb& centroidBounds) const;

    const std::vector<Aabb>& primBounds_;
    const std::vector<Vec3>& centroids_;
    const BvhBuildConfig& config_;
};

// Bins the node's primitives along all usable axes in one pass, then sweeps the
// K - 1 planes between bins on each axis and keeps the cheapest; ties go to the
// lower axis and plane, so the result is deterministic.
SahSplit Builder::findSahSplit(const uint32_t* prims, uint32_t count,
                               const std::array<AxisBinning, 3>& binnings, double nodeArea) const {
    const int binCount = config_.binCount;
    std::array<std::array<Bin, kMaxBins>, 3> bins{};
    for (uint32_t i = 0; i < count; ++i) {
        const Aabb& box = primBounds_[prims[i]];
        const Vec3& centroid = centroids_[prims[i]];
        for (int axis = 0; axis < 3; ++axis) {
            if (!binnings[axis].usable()) continue;
            Bin& bin = bins[axis][binnings[axis].binOf(centroid[axis])];
            bin.bounds.extend(box);
            ++bin.count;
        }
    }
    SahSplit best;
    for (int axis = 0; axis < 3; ++axis) {
        if (!binnings[axis].usable()) continue;
        const std::array<Bin, kMaxBins>& axisBins = bins[axis];
        // rightBox[k], rightCount[k]: the union of bins k .. K-1.
        std::array<Aabb, kMaxBins> rightBox{};
        std::array<uint32_t, kMaxBins> rightCount{};
        Aabb right;
        uint32_t inRight = 0;
        for (int k = binCount - 1; k > 0; --k) {
            right.extend(axisBins[k].bounds);
            inRight += axisBins[k].count;
            rightBox[k] = right;
            rightCount[k] = inRight;
        }
        Aabb left;
        uint32_t inLeft = 0;
        for (int k = 1; k < binCount; ++k) {
            left.extend(axisBins[k - 1].bounds);
            inLeft += axisBins[k - 1].count;
            // Both end bins are occupied by construction of the map, but an empty
            // side would make an empty leaf, so it is never a candidate.
            if (inLeft == 0 || rightCount[k] == 0) continue;
            const double cost =
                config_.traversalCost * nodeArea +
                config_.intersectionCost * (inLeft * left.halfArea() + rightCount[k] * rightBox[k].halfArea());
            if (!best.valid() || cost < best.cost) best = SahSplit{axis, k, cost, left, rightBox[k]};
        }
    }
    return best;
}

// Object median along the widest centroid axis: the fallback when binning finds
// no plane (all centroids equal) or the depth budget is nearly spent. The left
// side gets ceil(n / 2), as medianSplitLevels assumes. Ties are broken by index so
// the result depends only on the set of primitives, not their incoming order.
uint32_t* Builder::medianSplit(uint32_t* begin, uint32_t* end, const Aabb& centroidBounds) const {
    const Vec3 extent = centroidBounds.hi - centroidBounds.lo;
    const int axis = (extent.x >= extent.y && extent.x >= extent.z) ? 0 : (extent.y >= extent.z ? 1 : 2);
    uint32_t* mid = begin + (end - begin + 1) / 2;
    std::nth_element(begin, mid, end, [&](uint32_t a, uint32_t b) {
        const float ca = centroids_[a][axis], cb = centroids_[b][axis];
        return ca < cb || (ca == cb && a < b);
    });
    return mid;
}

void Builder::boundsOf(const uint32_t* begin, const uint32_t* end, Aabb& bounds, Aabb& centroidBounds) const {
    for (const uint32_t* p = begin; p != end; ++p) {
        bounds.extend(primBounds_[*p]);
        centroidBounds.extend(centroids_[*p]);
    }
}

// The tree is the same whatever the thread count: the top levels are built first,
// on the calling thread, down to the nodes of at most `grain` primitives (a fixed
// function of the input), then those subtrees are built as independent tasks into
// their own node arrays and spliced in, in depth-first order. Each subtree works on
// its own slots of primOrder, and the totals are summed in the same order.
Bvh Builder::build() {
    Bvh bvh;
    const uint32_t primCount = static_cast<uint32_t>(primBounds_.size());
    bvh.primOrder.resize(primCount);
    std::iota(bvh.primOrder.begin(), bvh.primOrder.end(), 0u);
    if (primCount == 0) return bvh;
    assert(1 + medianSplitLevels(primCount, config_.maxLeafSize) <= config_.maxDepth);

    bvh.nodes.reserve(2 * static_cast<size_t>(primCount) - 1);
    bvh.nodes.emplace_back();
    const uint32_t grain =
        primCount > 2 * uint32_t(config_.parallelGrain) ? std::max(uint32_t(config_.parallelGrain), primCount / 64) : 0;
    Totals totals;
    std::vector<Task> subtrees;
    Task root{0, 0, primCount, 1, {}, {}};
    boundsOf(bvh.primOrder.data(), bvh.primOrder.data() + primCount, root.bounds, root.centroidBounds);
    buildSubtree(root, bvh.primOrder, bvh.nodes, totals, grain, &subtrees);

    struct Subtree {
        std::vector<BvhNode> nodes;  // [0] is the subtree's root; child indices local
        Totals totals;
    };
    std::vector<Subtree> built(subtrees.size());
    platform::parallelFor(int(subtrees.size()), [&](int i, int) {
        Task local = subtrees[i];
        local.node = 0;
        built[i].nodes.reserve(2 * size_t(local.end - local.begin) - 1);
        built[i].nodes.emplace_back();
        buildSubtree(local, bvh.primOrder, built[i].nodes, built[i].totals, 0, nullptr);
    });
    for (size_t i = 0; i < subtrees.size(); ++i) {
        // Local node j > 0 goes to offset + j; leaves keep their primOrder slots.
        const uint32_t offset = static_cast<uint32_t>(bvh.nodes.size()) - 1;
        const std::vector<BvhNode>& nodes = built[i].nodes;
        for (size_t j = 0; j < nodes.size(); ++j) {
            BvhNode node = nodes[j];
            if (!node.isLeaf()) node.first += offset;
            if (j == 0) {
                bvh.nodes[subtrees[i].node] = node;
            } else {
                bvh.nodes.push_back(node);
            }
        }
        const Totals& t = built[i].totals;
        totals.leafCount += t.leafCount;
        totals.depth = std::max(totals.depth, t.depth);
        totals.areaWeightedCost += t.areaWeightedCost;
        totals.unweightedCost += t.unweightedCost;
    }
    bvh.leafCount = totals.leafCount;
    bvh.depth = totals.depth;
    const double rootArea = bvh.nodes[0].bounds.halfArea();
    bvh.sahCost = rootArea > 0.0 ? totals.areaWeightedCost / rootArea : totals.unweightedCost;
    return bvh;
}

void Builder::buildSubtree(const Task& root, std::vector<uint32_t>& primOrder, std::vector<BvhNode>& nodes,
                           Totals& totals, uint32_t deferBelow, std::vector<Task>* deferred) const {
    // Depth first, left child first; an explicit stack, since degenerate input
    // can make the tree as deep as maxDepth.
    std::vector<Task> tasks{root};
    while (!tasks.empty()) {
        const Task task = tasks.back();
        tasks.pop_back();
        uint32_t* prims = primOrder.data() + task.begin;
        const uint32_t count = task.end - task.begin;
        if (count <= deferBelow && deferred != nullptr) {
            deferred->push_back(task);
            continue;
        }

        const Aabb& bounds = task.bounds;
        const Aabb& centroidBounds = task.centroidBounds;
        const double area = bounds.halfArea();
        nodes[task.node].bounds = bounds;

        const std::array<AxisBinning, 3> binnings{AxisBinning(centroidBounds, 0, config_.binCount),
                                                  AxisBinning(centroidBounds, 1, config_.binCount),
                                                  AxisBinning(centroidBounds, 2, config_.binCount)};
        const bool mayUseSah =
            medianSplitLevels(count, config_.maxLeafSize) < config_.maxDepth - task.level;
        const SahSplit split = mayUseSah ? findSahSplit(prims, count, binnings, area) : SahSplit{};
        // SAH leaf test, multiplied through by the node's area so a zero-area
        // node needs no division.
        const double leafCost = config_.intersectionCost * count;
        if (count <= static_cast<uint32_t>(config_.maxLeafSize) &&
            (!split.valid() || leafCost * area <= split.cost)) {
            nodes[task.node].first = task.begin;
            nodes[task.node].count = count;
            ++totals.leafCount;
            totals.depth = std::max(totals.depth, task.level);
            totals.areaWeightedCost += leafCost * area;
            totals.unweightedCost += leafCost;
            continue;
        }

        uint32_t* mid;
        Aabb leftBounds, rightBounds, leftCentroids, rightCentroids;
        if (split.valid()) {
            const AxisBinning& binning = binnings[split.axis];
            // The predicate also gathers each side's centroid box: extending by the
            // same point twice changes nothing, however often std::partition asks.
            mid = std::partition(prims, prims + count, [&](uint32_t p) {
                const Vec3& c = centroids_[p];
                const bool left = binning.binOf(c[split.axis]) < split.bin;
                (left ? leftCentroids : rightCentroids).extend(c);
                return left;
            });
            leftBounds = split.left;
            rightBounds = split.right;
        } else {
            mid = medianSplit(prims, prims + count, centroidBounds);
            boundsOf(prims, mid, leftBounds, leftCentroids);
            boundsOf(mid, prims + count, rightBounds, rightCentroids);
        }
        const uint32_t splitSlot = task.begin + static_cast<uint32_t>(mid - prims);
        assert(splitSlot > task.begin && splitSlot < task.end);

        const uint32_t leftChild = static_cast<uint32_t>(nodes.size());
        nodes.emplace_back();
        nodes.emplace_back();
        nodes[task.node].first = leftChild;
        totals.areaWeightedCost += config_.traversalCost * area;
        totals.unweightedCost += config_.traversalCost;
        tasks.push_back(Task{leftChild + 1, splitSlot, task.end, task.level + 1, rightBounds, rightCentroids});
        tasks.push_back(Task{leftChild, task.begin, splitSlot, task.level + 1, leftBounds, leftCentroids});
    }
}

}  // namespace

Bvh buildBvh(const std::vector<Aabb>& primBounds, const std::vector<Vec3>& centroids,
             const BvhBuildConfig& config) {
    assert(primBounds.size() == centroids.size());
    assert(config.binCount >= 2 && config.binCount <= kMaxBins);
    assert(config.maxLeafSize >= 1);
    return Builder(primBounds, centroids, config).build();
}

}  // namespace rt
