// A discrete distribution over n items with given non-negative weights
// (sampling by binary search over the CDF). Used to pick lights by power, and as the
// rows and columns of an environment map's piecewise-constant 2D distribution.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rt {

class Distribution1D {
public:
    Distribution1D() = default;
    explicit Distribution1D(const std::vector<double>& weights);

    size_t size() const { return pmf_.size(); }
    double total() const { return total_; }
    float pmf(size_t i) const { return pmf_[i]; }
    // Index whose CDF interval contains u in [0, 1); never an item of weight 0.
    size_t sample(float u) const;
    // The same index, and where u lies within its CDF interval, in [0, 1): the number
    // for a continuous position within the item (pbrt's PiecewiseConstant1D).
    size_t sample(float u, float& within) const;

private:
    std::vector<float> pmf_;
    std::vector<double> cdf_;  // cdf_[i] = sum of pmf of items < i+1; cdf_.back() == 1
    double total_ = 0.0;
};

}  // namespace rt
