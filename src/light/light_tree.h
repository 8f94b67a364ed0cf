// A light BVH for picking one of many lights from a shading point (Conty Estevez and
// Kulla 2018, "Importance sampling of many lights with adaptive tree splitting"; the
// single-sample traversal, without the paper's splitting). Built once per scene over the
// finite lights; every node bounds its emitters by box, power and normal cone
// (light/light_bounds.h). From a point, the traversal descends from the root choosing
// each child with probability proportional to its importance (the paper's eq. 3: power
// times the bound on the emitted cosine over the squared distance), so near lights facing
// the point are chosen often and lights behind it never. The probability of a given light
// is the product of the choices on its root-to-leaf path, recomputed by pmf() with the
// same arithmetic as sample(), so the two agree bit for bit (MIS needs them to).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "light/light_bounds.h"

namespace rt {

class LightTree {
public:
    LightTree() = default;
    // Light i of the caller is lights[i]; every one must have power > 0. A node whose
    // lights form one flat patch (parallel normals, their area at least half of the disc
    // of the node's bounding sphere) of radius at most clusterRadius is a leaf holding
    // them all, chosen among by power: from anywhere but close to it, the tree would
    // weigh them alike, and a search in a table costs less than a descent.
    explicit LightTree(const std::vector<LightBounds>& lights, float clusterRadius = 0.0f);

    bool empty() const { return nodes_.empty(); }
    size_t nodeCount() const { return nodes_.size(); }
    size_t bytes() const {
        return nodes_.capacity() * sizeof(Node) + trails_.capacity() * sizeof(uint64_t) +
               clusters_.capacity() * sizeof(Cluster) + (slots_.capacity() + slotOf_.capacity()) * sizeof(uint32_t) +
               cdf_.capacity() * sizeof(float);
    }

    // Picks a light as seen from p with u in [0, 1): its index and probability (false only
    // when the tree is empty). The probabilities of all lights sum to 1 from every point.
    bool sample(const Vec3& p, float u, uint32_t& light, float& pmf) const;
    // The probability with which sample() picks light from p (0 if it never does).
    float pmf(const Vec3& p, uint32_t light) const;

    // A node, 44 bytes: the bounding sphere of its box (centre and radius), the
    // normal cone (axis, cos and sin theta_o), the power (divided by the total, so
    // importances stay far from overflow) and one word: leaf flag, two-sided flag and the
    // light's index or the first of the two adjacent children.
    struct Node {
        Vec3 center;
        float radius;
        Vec3 axis;
        float cosTheta, sinTheta;
        float power;
        uint32_t word;

        static constexpr uint32_t kLeaf = 1u << 31, kTwoSided = 1u << 30, kCluster = 1u << 29,
                                  kIndex = kCluster - 1;
        bool leaf() const { return word & kLeaf; }
        bool cluster() const { return word & kCluster; }  // a leaf of several lights: index is the cluster's
        bool twoSided() const { return word & kTwoSided; }
        uint32_t index() const { return word & kIndex; }
    };
    static_assert(sizeof(Node) == 44, "the node layout the comment describes");
    // Importance of node n's lights at p (the paper's eq. 3, without the receiver's normal).
    static float importance(const Node& n, const Vec3& p);

private:
    struct Item {
        LightBounds bounds;
        uint32_t light;
    };
    // Children c and c + 1 are taken from p in proportion to w0 and w1 (sample() and pmf()).
    void childWeights(uint32_t c, const Vec3& p, float& w0, float& w1) const;
    // From the root to a leaf (returned), the second child wherever goRight(w0, w1) says,
    // each step's probability multiplied into prob: sample() and pmf() share it, so the
    // probability of a light is the same bits both ways.
    template <class GoRight>
    uint32_t descend(const Vec3& p, float& prob, GoRight goRight) const;
    void build(std::vector<Item>& items, size_t begin, size_t end, uint32_t node, uint64_t trail, int depth);

    // A leaf of several lights: slots [first, first + count), chosen by cdf_ over them.
    struct Cluster {
        uint32_t first, count;
    };
    // The probability of slot s of cluster k (the difference of its CDF values).
    float slotProbability(const Cluster& k, uint32_t s) const { return cdf_[s] - (s > k.first ? cdf_[s - 1] : 0.0f); }
    void makeCluster(const std::vector<Item>& items, size_t begin, size_t end, uint32_t node, uint64_t trail);

    std::vector<Node> nodes_;      // root first; a node's children adjacent
    std::vector<uint64_t> trails_;  // per light: bit k is the child taken at depth k
    std::vector<Cluster> clusters_;
    std::vector<uint32_t> slots_;   // the lights of the clusters, cluster by cluster
    std::vector<float> cdf_;        // per slot: its cluster's CDF up to it (1 at a cluster's last)
    std::vector<uint32_t> slotOf_;  // per light: its slot, if in a cluster
    float clusterRadius_ = 0.0f;
};

}  // namespace rt
