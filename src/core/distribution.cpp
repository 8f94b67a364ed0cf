#include "core/distribution.h"

#include <algorithm>

namespace rt {

Distribution1D::Distribution1D(const std::vector<double>& weights)
    : pmf_(weights.size()), cdf_(weights.size()) {
    for (double w : weights) total_ += w;
    double running = 0.0;
    for (size_t i = 0; i < weights.size(); ++i) {
        pmf_[i] = total_ > 0.0 ? static_cast<float>(weights[i] / total_) : 0.0f;
        running += total_ > 0.0 ? weights[i] / total_ : 0.0;
        cdf_[i] = running;
    }
    if (!cdf_.empty()) cdf_.back() = 1.0;
}

size_t Distribution1D::sample(float u) const {
    // First item whose CDF exceeds u; items of zero weight have an empty interval
    // and so are never returned.
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), static_cast<double>(u));
    const size_t i = static_cast<size_t>(it - cdf_.begin());
    return i < cdf_.size() ? i : cdf_.size() - 1;
}

size_t Distribution1D::sample(float u, float& within) const {
    const size_t i = sample(u);
    const double lo = i > 0 ? cdf_[i - 1] : 0.0;
    const double width = cdf_[i] - lo;
    within = width > 0.0 ? std::min(float((double(u) - lo) / width), 0x1.fffffep-1f) : 0.0f;
    within = std::max(within, 0.0f);
    return i;
}

}  // namespace rt
