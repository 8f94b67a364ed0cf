#include "accel/bvh_build.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <numeric>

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
    };

    SahSplit findSahSplit(const uint32_t* prims, uint32_t count,
                          const std::array<AxisBinning, 3>& binnings, double nodeArea) const;
    uint32_t* medianSplit(uint32_t* begin, uint32_t* end, const Aabb& centroidBounds) const;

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
        // rightArea[k], rightCount[k]: the union of bins k .. K-1.
        std::array<double, kMaxBins> rightArea{};
        std::array<uint32_t, kMaxBins> rightCount{};
        Aabb right;
        uint32_t inRight = 0;
        for (int k = binCount - 1; k > 0; --k) {
            right.extend(axisBins[k].bounds);
            inRight += axisBins[k].count;
            rightArea[k] = right.halfArea();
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
                config_.intersectionCost * (inLeft * left.halfArea() + rightCount[k] * rightArea[k]);
            if (!best.valid() || cost < best.cost) best = SahSplit{axis, k, cost};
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

Bvh Builder::build() {
    Bvh bvh;
    const uint32_t primCount = static_cast<uint32_t>(primBounds_.size());
    bvh.primOrder.resize(primCount);
    std::iota(bvh.primOrder.begin(), bvh.primOrder.end(), 0u);
    if (primCount == 0) return bvh;
    assert(1 + medianSplitLevels(primCount, config_.maxLeafSize) <= config_.maxDepth);

    bvh.nodes.reserve(2 * static_cast<size_t>(primCount) - 1);
    bvh.nodes.emplace_back();
    double rootArea = 0.0;
    double areaWeightedCost = 0.0;  // sum of cost * area; divided by the root's area at the end
    double unweightedCost = 0.0;    // the same with every area ratio 1
    // Depth first, left child first; an explicit stack, since degenerate input
    // can make the tree as deep as maxDepth.
    std::vector<Task> tasks{Task{0, 0, primCount, 1}};
    while (!tasks.empty()) {
        const Task task = tasks.back();
        tasks.pop_back();
        uint32_t* prims = bvh.primOrder.data() + task.begin;
        const uint32_t count = task.end - task.begin;

        Aabb bounds, centroidBounds;
        for (uint32_t i = 0; i < count; ++i) {
            bounds.extend(primBounds_[prims[i]]);
            centroidBounds.extend(centroids_[prims[i]]);
        }
        const double area = bounds.halfArea();
        if (task.node == 0) rootArea = area;
        bvh.nodes[task.node].bounds = bounds;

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
            bvh.nodes[task.node].first = task.begin;
            bvh.nodes[task.node].count = count;
            ++bvh.leafCount;
            bvh.depth = std::max(bvh.depth, task.level);
            areaWeightedCost += leafCost * area;
            unweightedCost += leafCost;
            continue;
        }

        uint32_t* mid;
        if (split.valid()) {
            const AxisBinning& binning = binnings[split.axis];
            mid = std::partition(prims, prims + count, [&](uint32_t p) {
                return binning.binOf(centroids_[p][split.axis]) < split.bin;
            });
        } else {
            mid = medianSplit(prims, prims + count, centroidBounds);
        }
        const uint32_t splitSlot = task.begin + static_cast<uint32_t>(mid - prims);
        assert(splitSlot > task.begin && splitSlot < task.end);

        const uint32_t leftChild = static_cast<uint32_t>(bvh.nodes.size());
        bvh.nodes.emplace_back();
        bvh.nodes.emplace_back();
        bvh.nodes[task.node].first = leftChild;
        areaWeightedCost += config_.traversalCost * area;
        unweightedCost += config_.traversalCost;
        tasks.push_back(Task{leftChild + 1, splitSlot, task.end, task.level + 1});
        tasks.push_back(Task{leftChild, task.begin, splitSlot, task.level + 1});
    }
    bvh.sahCost = rootArea > 0.0 ? areaWeightedCost / rootArea : unweightedCost;
    return bvh;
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
