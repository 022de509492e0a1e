#include "renderer/sampling/sampling.h"

#include <algorithm>

namespace ptcr {

Distribution1D::Distribution1D(const std::vector<double>& weights) {
    double total = 0.0;
    for (double w : weights) total += (w > 0.0 && std::isfinite(w)) ? w : 0.0;
    if (!(total > 0.0)) return;
    cdf_.resize(weights.size() + 1);
    pmf_.resize(weights.size());
    cdf_[0] = 0.0;
    for (size_t i = 0; i < weights.size(); ++i) {
        double w = (weights[i] > 0.0 && std::isfinite(weights[i])) ? weights[i] : 0.0;
        cdf_[i + 1] = cdf_[i] + w / total;
        pmf_[i] = static_cast<float>(w / total);
    }
    cdf_.back() = 1.0;
}

size_t Distribution1D::sample(float u) const {
    // First i with cdf_[i + 1] > u, skipping zero-probability entries.
    auto it = std::upper_bound(cdf_.begin() + 1, cdf_.end(), double(u));
    size_t i = static_cast<size_t>(it - cdf_.begin()) - 1;
    i = std::min(i, pmf_.size() - 1);
    while (pmf_[i] == 0.0f && i > 0) --i;  // only reachable through rounding at the ends
    return i;
}

}  // namespace ptcr
