#include "accel/bvh_build.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <utility>

#include "platform/simd.h"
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
    Box4 bounds;
    uint32_t count;
};

class Builder {
public:
    Builder(std::vector<PrimRef> refs, const BvhBuildConfig& config) : refs_(std::move(refs)), config_(config) {}

    Bvh build();

private:
    struct Task {
        uint32_t node;
        uint32_t begin, end;  // slots of refs_ (and of the Bvh's primOrder)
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

    // Builds the subtree of `root` into nodes (root.node already there), reordering
    // its slots of refs_. Nodes of at most deferBelow primitives (0: none) are not
    // split but appended to `deferred`, in depth-first order.
    void buildSubtree(const Task& root, std::vector<BvhNode>& nodes, Totals& totals, uint32_t deferBelow,
                      std::vector<Task>* deferred);

    SahSplit findSahSplit(const PrimRef* prims, uint32_t count, const std::array<AxisBinning, 3>& binnings,
                          double nodeArea) const;
    static PrimRef* medianSplit(PrimRef* begin, PrimRef* end, const Aabb& centroidBounds);
    // The boxes of the primitives and of their centroids in [begin, end).
    static void boundsOf(const PrimRef* begin, const PrimRef* end, Aabb& bounds, Aabb& centroidBounds);

    std::vector<PrimRef> refs_;
    const BvhBuildConfig& config_;
};

// The bins of some primitives along all three axes (an axis that cannot be binned
// puts everything in bin 0). Only the first binCount of each axis are used.
struct BinSet {
    std::array<std::array<Bin, kMaxBins>, 3> bins;
    std::array<uint32_t, 3> occupied{};  // bit k: bin k has primitives

    explicit BinSet(int binCount) {
        for (int axis = 0; axis < 3; ++axis) std::fill_n(bins[axis].begin(), binCount, Bin{Box4::empty(), 0});
    }
    void add(const PrimRef* prims, uint32_t count, const std::array<AxisBinning, 3>& binnings, int binCount) {
        // AxisBinning::binOf on three lanes at once: the same operations, so the same bins.
        const platform::float4 origin{binnings[0].origin, binnings[1].origin, binnings[2].origin, 0.0f};
        const platform::float4 scale{binnings[0].scale, binnings[1].scale, binnings[2].scale, 0.0f};
        const platform::int4 lastBin{binCount - 1, binCount - 1, binCount - 1, 0};
        for (uint32_t i = 0; i < count; ++i) {
            const Box4& box = prims[i].box;
            const Vec3& c = prims[i].centroid;
            const platform::int4 k = platform::min4(
                platform::truncate4((platform::float4{c.x, c.y, c.z, 0.0f} - origin) * scale), lastBin);
            for (int axis = 0; axis < 3; ++axis) {
                Bin& bin = bins[axis][k[axis]];
                bin.bounds.extend(box);
                ++bin.count;
                occupied[axis] |= 1u << k[axis];
            }
        }
    }
    // Unions and sums are exact, so merging in any order gives the bins of one pass.
    void merge(const BinSet& other, int binCount) {
        for (int axis = 0; axis < 3; ++axis) {
            for (int k = 0; k < binCount; ++k) {
                bins[axis][k].bounds.extend(other.bins[axis][k].bounds);
                bins[axis][k].count += other.bins[axis][k].count;
            }
            occupied[axis] |= other.occupied[axis];
        }
    }
};

// Nodes of at least this many primitives are binned in chunks of kBinningChunk on the
// platform threads (the top of the tree, built before its subtrees run in parallel).
constexpr uint32_t kBinningChunk = 32768;

// Bins the node's primitives along all three axes, then sweeps the K - 1 planes
// between bins on each usable axis and keeps the cheapest; ties go to the lower axis
// and plane, so the result is deterministic.
SahSplit Builder::findSahSplit(const PrimRef* prims, uint32_t count, const std::array<AxisBinning, 3>& binnings,
                               double nodeArea) const {
    const int binCount = config_.binCount;
    BinSet set(binCount);
    if (count < 2 * kBinningChunk) {
        set.add(prims, count, binnings, binCount);
    } else {
        const int chunks = int((count + kBinningChunk - 1) / kBinningChunk);
        const std::vector<BinSet>::size_type chunkCount = size_t(chunks);
        std::vector<BinSet> partial(chunkCount, BinSet(binCount));
        platform::parallelFor(chunks, [&](int chunk, int) {
            const uint32_t begin = uint32_t(chunk) * kBinningChunk;
            partial[size_t(chunk)].add(prims + begin, std::min(kBinningChunk, count - begin), binnings, binCount);
        });
        for (const BinSet& p : partial) set.merge(p, binCount);
    }
    const auto& bins = set.bins;
    const std::array<uint32_t, 3>& occupiedBins = set.occupied;
    SahSplit best;
    for (int axis = 0; axis < 3; ++axis) {
        if (!binnings[axis].usable()) continue;
        const std::array<Bin, kMaxBins>& axisBins = bins[axis];
        // Only the planes just above an occupied bin: a plane above an empty bin splits
        // the primitives as the one below it does, at the same cost, and ties go to the
        // lower plane, so leaving those out changes nothing (and small nodes have few).
        std::array<int, kMaxBins> occupied;
        int occupiedCount = 0;
        for (uint32_t bits = occupiedBins[axis]; bits != 0; bits &= bits - 1)
            occupied[occupiedCount++] = platform::lowestBit(bits);
        // The right side of candidate j, whose left side is occupied[0 .. j]: the union
        // of occupied[j + 1 ..].
        std::array<Box4, kMaxBins> rightBox;
        std::array<double, kMaxBins> rightArea;
        std::array<uint32_t, kMaxBins> rightCount;
        Box4 right = Box4::empty();
        uint32_t inRight = 0;
        for (int j = occupiedCount - 1; j > 0; --j) {
            const Bin& bin = axisBins[occupied[j]];
            right.extend(bin.bounds);
            inRight += bin.count;
            rightBox[j - 1] = right;
            rightCount[j - 1] = inRight;
            rightArea[j - 1] = right.halfArea();
        }
        Box4 left = Box4::empty();
        uint32_t inLeft = 0;
        for (int j = 0; j + 1 < occupiedCount; ++j) {
            const Bin& bin = axisBins[occupied[j]];
            left.extend(bin.bounds);
            inLeft += bin.count;
            const double cost = config_.traversalCost * nodeArea +
                                config_.intersectionCost * (inLeft * left.halfArea() + rightCount[j] * rightArea[j]);
            if (!best.valid() || cost < best.cost)
                best = SahSplit{axis, occupied[j] + 1, cost, left.aabb(), rightBox[j].aabb()};
        }
    }
    return best;
}

// Object median along the widest centroid axis: the fallback when binning finds
// no plane (all centroids equal) or the depth budget is nearly spent. The left
// side gets ceil(n / 2), as medianSplitLevels assumes. Ties are broken by id so
// the result depends only on the set of primitives, not their incoming order.
PrimRef* Builder::medianSplit(PrimRef* begin, PrimRef* end, const Aabb& centroidBounds) {
    const Vec3 extent = centroidBounds.hi - centroidBounds.lo;
    const int axis = (extent.x >= extent.y && extent.x >= extent.z) ? 0 : (extent.y >= extent.z ? 1 : 2);
    PrimRef* mid = begin + (end - begin + 1) / 2;
    std::nth_element(begin, mid, end, [&](const PrimRef& a, const PrimRef& b) {
        const float ca = a.centroid[axis], cb = b.centroid[axis];
        return ca < cb || (ca == cb && a.id < b.id);
    });
    return mid;
}

void Builder::boundsOf(const PrimRef* begin, const PrimRef* end, Aabb& bounds, Aabb& centroidBounds) {
    Box4 box = Box4::empty(), centroids = Box4::empty();
    for (const PrimRef* p = begin; p != end; ++p) {
        box.extend(p->box);
        centroids.extend(p->centroid);
    }
    bounds = box.aabb();
    centroidBounds = centroids.aabb();
}

// The tree is the same whatever the thread count: the top levels are built first,
// on the calling thread, down to the nodes of at most `grain` primitives (a fixed
// function of the input), then those subtrees are built as independent tasks into
// their own node arrays and spliced in, in depth-first order. Each subtree works on
// its own slots of refs_, and the totals are summed in the same order.
Bvh Builder::build() {
    Bvh bvh;
    const uint32_t primCount = static_cast<uint32_t>(refs_.size());
    if (primCount == 0) return bvh;
    assert(1 + medianSplitLevels(primCount, config_.maxLeafSize) <= config_.maxDepth);

    bvh.nodes.reserve(2 * static_cast<size_t>(primCount) - 1);
    bvh.nodes.emplace_back();
    const uint32_t grain =
        primCount > 2 * uint32_t(config_.parallelGrain) ? std::max(uint32_t(config_.parallelGrain), primCount / 64) : 0;
    Totals totals;
    std::vector<Task> subtrees;
    Task root{0, 0, primCount, 1, {}, {}};
    boundsOf(refs_.data(), refs_.data() + primCount, root.bounds, root.centroidBounds);
    buildSubtree(root, bvh.nodes, totals, grain, &subtrees);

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
        buildSubtree(local, built[i].nodes, built[i].totals, 0, nullptr);
    });
    // The refs are done with: their ids in slot order are the primOrder. Freed before
    // the splice, which then holds the nodes twice at most one subtree's worth.
    bvh.primOrder.reserve(primCount);
    for (const PrimRef& ref : refs_) bvh.primOrder.push_back(ref.id);
    std::vector<PrimRef>().swap(refs_);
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
        std::vector<BvhNode>().swap(built[i].nodes);
    }
    bvh.leafCount = totals.leafCount;
    bvh.depth = totals.depth;
    const double rootArea = bvh.nodes[0].bounds.halfArea();
    bvh.sahCost = rootArea > 0.0 ? totals.areaWeightedCost / rootArea : totals.unweightedCost;
    return bvh;
}

void Builder::buildSubtree(const Task& root, std::vector<BvhNode>& nodes, Totals& totals, uint32_t deferBelow,
                           std::vector<Task>* deferred) {
    // Depth first, left child first; an explicit stack, since degenerate input
    // can make the tree as deep as maxDepth.
    std::vector<Task> tasks{root};
    while (!tasks.empty()) {
        const Task task = tasks.back();
        tasks.pop_back();
        PrimRef* prims = refs_.data() + task.begin;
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

        PrimRef* mid;
        Aabb leftBounds, rightBounds, leftCentroids, rightCentroids;
        if (split.valid()) {
            const AxisBinning& binning = binnings[split.axis];
            // The predicate also gathers each side's centroid box: extending by the
            // same point twice changes nothing, however often std::partition asks.
            Box4 centroids[2] = {Box4::empty(), Box4::empty()};
            mid = std::partition(prims, prims + count, [&](const PrimRef& p) {
                const bool left = binning.binOf(p.centroid[split.axis]) < split.bin;
                centroids[left].extend(p.centroid);
                return left;
            });
            leftCentroids = centroids[1].aabb();
            rightCentroids = centroids[0].aabb();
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

Bvh buildBvh(std::vector<PrimRef> refs, const BvhBuildConfig& config) {
    assert(config.binCount >= 2 && config.binCount <= kMaxBins);
    assert(config.maxLeafSize >= 1);
    return Builder(std::move(refs), config).build();
}

Bvh buildBvh(const std::vector<Aabb>& primBounds, const std::vector<Vec3>& centroids,
             const BvhBuildConfig& config) {
    assert(primBounds.size() == centroids.size());
    std::vector<PrimRef> refs;
    refs.reserve(primBounds.size());
    for (size_t i = 0; i < primBounds.size(); ++i) refs.push_back(PrimRef::of(primBounds[i], centroids[i], uint32_t(i)));
    return buildBvh(std::move(refs), config);
}

}  // namespace rt
