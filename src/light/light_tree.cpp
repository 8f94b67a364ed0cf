#include "light/light_tree.h"

#include <algorithm>
#include <cmath>

namespace rt {

namespace {

constexpr int kBuckets = 12;
// Below this depth a node is split by the orientation-aware cost; from it on at the
// median, so that no root-to-leaf path outgrows the 64 bits of a light's trail.
constexpr int kCostSplitDepth = 32;
constexpr float kOneBelow = 0x1.fffffep-1f;  // the largest float below 1
// Normals this close to parallel count as one plane's (float normals of one flat mesh
// differ by rounding, and cone unions add a little).
constexpr float kClusterConeAngle = 2e-3f;

float surfaceArea(const LightBounds& b) {
    const Vec3 e = glm::max(b.hi - b.lo, Vec3(0.0f));
    return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
}

// The paper's surface area orientation heuristic (eq. 4) for one side of a split, without
// the aspect factor K_r, which the caller applies per axis.
float splitCost(const LightBounds& b) { return b.power * orientationMeasure(b.cone) * surfaceArea(b); }

}  // namespace

LightTree::LightTree(const std::vector<LightBounds>& lights, float clusterRadius) : clusterRadius_(clusterRadius) {
    if (lights.empty()) return;
    std::vector<Item> items(lights.size());
    double total = 0.0;
    for (uint32_t i = 0; i < lights.size(); ++i) {
        items[i] = {lights[i], i};
        total += lights[i].power;
    }
    // Normalised powers: a node's importance is at most its power over a squared distance
    // clamped by its radius, far from float's range even for tiny boxes.
    for (Item& item : items) item.bounds.power = float(item.bounds.power / total);
    trails_.assign(lights.size(), 0);
    slotOf_.assign(lights.size(), 0);
    nodes_.reserve(2 * lights.size() - 1);
    nodes_.push_back({});
    build(items, 0, items.size(), 0, 0, 0);
}

void LightTree::build(std::vector<Item>& items, size_t begin, size_t end, uint32_t node, uint64_t trail, int depth) {
    LightBounds all;
    Vec3 cLo(kInfinity), cHi(-kInfinity);
    for (size_t i = begin; i < end; ++i) {
        all = unite(all, items[i].bounds);
        cLo = glm::min(cLo, items[i].bounds.centroid());
        cHi = glm::max(cHi, items[i].bounds.centroid());
    }
    {
        Node& n = nodes_[node];
        n.center = all.centroid();
        const Vec3 diag = all.hi - all.lo;
        // Padded for the rounding of the centre and the length, so the sphere holds the box.
        n.radius = 0.5f * glm::length(diag) * (1.0f + 1e-5f) + 1e-6f * maxComponent(glm::abs(n.center));
        n.axis = all.cone.axis;
        // theta_o = pi gives -1 exactly; rounding of cos only matters at the edge of the cone.
        const SinCos theta = sinCosAngle(all.cone.theta);
        n.cosTheta = all.cone.theta >= kPi ? -1.0f : theta.cos;
        n.sinTheta = all.cone.theta >= kPi ? 0.0f : theta.sin;
        n.power = all.power;
        n.word = all.twoSided ? Node::kTwoSided : 0u;
    }
    if (end - begin == 1) {
        nodes_[node].word |= Node::kLeaf | items[begin].light;
        trails_[items[begin].light] = trail;
        return;
    }
    const float radius = 0.5f * glm::length(all.hi - all.lo);
    if (all.cone.theta <= kClusterConeAngle && radius <= clusterRadius_ && all.area >= 0.5f * kPi * radius * radius) {
        makeCluster(items, begin, end, node, trail);
        return;
    }

    // Bucketed split by the orientation-aware cost over the three axes (sec. 4.4).
    size_t mid = begin + (end - begin) / 2;
    const Vec3 extent = all.hi - all.lo;
    const float maxExtent = std::max({extent.x, extent.y, extent.z});
    float bestCost = kInfinity;
    int bestAxis = -1, bestSplit = 0;
    for (int axis = 0; axis < 3 && depth < kCostSplitDepth; ++axis) {
        const float span = cHi[axis] - cLo[axis];
        if (!(span > 0.0f)) continue;
        LightBounds bucket[kBuckets];
        for (size_t i = begin; i < end; ++i) {
            const int b = std::min(int(kBuckets * ((items[i].bounds.centroid()[axis] - cLo[axis]) / span)), kBuckets - 1);
            bucket[b] = unite(bucket[b], items[i].bounds);
        }
        // K_r: splits across a thin box's short side cost more.
        const float aspect = extent[axis] > 0.0f ? maxExtent / extent[axis] : 1.0f;
        LightBounds below[kBuckets];
        for (int b = 0; b < kBuckets; ++b) below[b] = b ? unite(below[b - 1], bucket[b]) : bucket[b];
        LightBounds above;
        for (int split = kBuckets - 2; split >= 0; --split) {
            above = unite(above, bucket[split + 1]);
            if (below[split].power <= 0.0f || above.power <= 0.0f) continue;
            const float cost = aspect * (splitCost(below[split]) + splitCost(above));
            if (cost < bestCost) {
                bestCost = cost;
                bestAxis = axis;
                bestSplit = split;
            }
        }
    }
    if (bestAxis >= 0) {
        const float span = cHi[bestAxis] - cLo[bestAxis];
        const auto it = std::partition(items.begin() + begin, items.begin() + end, [&](const Item& item) {
            const float c = item.bounds.centroid()[bestAxis];
            return std::min(int(kBuckets * ((c - cLo[bestAxis]) / span)), kBuckets - 1) <= bestSplit;
        });
        mid = size_t(it - items.begin());
    }
    if (bestAxis < 0 || mid == begin || mid == end) {
        mid = begin + (end - begin) / 2;
        // Coincident centroids, or deep: halves by count along the widest centroid axis.
        const Vec3 cExtent = cHi - cLo;
        const int axis = cExtent.x > cExtent.y ? (cExtent.x > cExtent.z ? 0 : 2) : (cExtent.y > cExtent.z ? 1 : 2);
        std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end,
                         [axis](const Item& a, const Item& b) {
                             return a.bounds.centroid()[axis] < b.bounds.centroid()[axis] ||
                                    (a.bounds.centroid()[axis] == b.bounds.centroid()[axis] && a.light < b.light);
                         });
    }
    const auto first = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[node].word |= first;
    build(items, begin, mid, first, trail, depth + 1);
    build(items, mid, end, first + 1, trail | (uint64_t(1) << depth), depth + 1);
}

namespace {

// Inlined where used: both children's evaluations then overlap in the pipeline.
#define RT_LIGHT_TREE_INLINE inline __attribute__((always_inline))

RT_LIGHT_TREE_INLINE float nodeImportance(const LightTree::Node& n, const Vec3& p) {
    // cos theta' with theta' = max(0, theta - theta_o - theta_u) (eq. 3): theta from the
    // cone's axis to p, theta_u the half-angle of the bounding sphere seen from p. By
    // angle-difference identities on lengths scaled by |d| (no inverse trigonometry, and
    // two square roots and one division: the divider is what a level of the descent
    // waits for). Branch-free (selects, not jumps): the two children of a node are
    // evaluated side by side, and which case applies is not predictable.
    const Vec3 d = p - n.center;
    const float d2 = glm::dot(d, d), r2 = n.radius * n.radius;
    const float cosDir = glm::dot(n.axis, d);                          // cos theta |d|
    const float c = n.twoSided() ? std::fabs(cosDir) : cosDir;
    const float s = std::sqrt(std::max(0.0f, d2 - c * c));             // sin theta |d|
    const float cX = c * n.cosTheta + s * n.sinTheta;                  // cos(theta - theta_o) |d|
    const float sX = s * n.cosTheta - c * n.sinTheta;                  // sin(theta - theta_o) |d|
    const float t = std::sqrt(std::max(0.0f, d2 - r2));                // cos theta_u |d| (sin: radius)
    // theta' = 0 where theta <= theta_o (sin(theta - theta_o) <= 0) or theta - theta_o <= theta_u.
    const bool within = sX <= 0.0f || cX >= t;
    const float cosBoundD2 = within ? d2 : cX * t + sX * n.radius;     // cos theta' |d|^2
    // Within the bounding sphere any direction is possible and the distance is clamped to
    // its radius (a point light's, 0, to a tiny length: the power is at most 1).
    const bool inside = d2 <= r2;
    const float inv = 1.0f / (inside ? std::max(r2, 1e-30f) : d2);
    // theta_e = pi/2 for every emitter: nothing is emitted past it.
    const float outside = cosBoundD2 > 0.0f ? n.power * cosBoundD2 * inv * inv : 0.0f;
    return inside ? n.power * inv : outside;
}

}  // namespace

void LightTree::makeCluster(const std::vector<Item>& items, size_t begin, size_t end, uint32_t node, uint64_t trail) {
    const Cluster k{uint32_t(slots_.size()), uint32_t(end - begin)};
    double sum = 0.0, total = 0.0;
    for (size_t i = begin; i < end; ++i) total += items[i].bounds.power;
    for (size_t i = begin; i < end; ++i) {
        const uint32_t light = items[i].light;
        sum += items[i].bounds.power;
        slotOf_[light] = uint32_t(slots_.size());
        trails_[light] = trail;
        slots_.push_back(light);
        cdf_.push_back(i + 1 == end ? 1.0f : float(sum / total));
    }
    nodes_[node].word |= Node::kLeaf | Node::kCluster | uint32_t(clusters_.size());
    clusters_.push_back(k);
}

float LightTree::importance(const Node& n, const Vec3& p) { return nodeImportance(n, p); }

RT_LIGHT_TREE_INLINE void LightTree::childWeights(uint32_t c, const Vec3& p, float& w0, float& w1) const {
    w0 = nodeImportance(nodes_[c], p);
    w1 = nodeImportance(nodes_[c + 1], p);
    if (w0 + w1 > 0.0f) return;
    // Neither child can reach p though their parent's looser bound could: by power, so
    // that the probabilities of all lights still sum to 1 (the light picked will not
    // light p, as it would not under any choice here).
    w0 = nodes_[c].power;
    w1 = nodes_[c + 1].power;
}

template <class GoRight>
uint32_t LightTree::descend(const Vec3& p, float& prob, GoRight goRight) const {
    uint32_t i = 0;
    while (!nodes_[i].leaf()) {
        const uint32_t c = nodes_[i].index();
        float w0, w1;
        childWeights(c, p, w0, w1);
        const float p0 = w0 / (w0 + w1);
        if (goRight(w0, w1)) {
            prob *= 1.0f - p0;
            i = c + 1;
        } else {
            prob *= p0;
            i = c;
        }
    }
    return i;
}

bool LightTree::sample(const Vec3& p, float u, uint32_t& light, float& pmf) const {
    if (nodes_.empty()) return false;
    float prob = 1.0f;
    // The first child with probability w0 / (w0 + w1): u (w0 + w1) < w0, without waiting
    // for the division, which only the probability needs; u is rescaled into the chosen
    // child's interval and used again below.
    const uint32_t i = descend(p, prob, [&u](float w0, float w1) {
        const float x = u * (w0 + w1);
        const bool right = !(x < w0);
        u = right ? std::min((x - w0) / w1, kOneBelow) : std::min(x / w0, kOneBelow);
        return right;
    });
    if (nodes_[i].cluster()) {
        const Cluster& k = clusters_[nodes_[i].index()];
        const float* first = cdf_.data() + k.first;
        const uint32_t s = k.first + std::min(uint32_t(std::upper_bound(first, first + k.count, u) - first), k.count - 1);
        light = slots_[s];
        prob *= slotProbability(k, s);
    } else {
        light = nodes_[i].index();
    }
    pmf = prob;
    return prob > 0.0f;
}

float LightTree::pmf(const Vec3& p, uint32_t light) const {
    if (nodes_.empty()) return 0.0f;
    uint64_t trail = trails_[light];  // the light's own path, a bit a level
    float prob = 1.0f;
    const uint32_t i = descend(p, prob, [&trail](float, float) {
        const bool right = trail & 1;
        trail >>= 1;
        return right;
    });
    if (nodes_[i].cluster()) prob *= slotProbability(clusters_[nodes_[i].index()], slotOf_[light]);
    return prob;
}

}  // namespace rt
