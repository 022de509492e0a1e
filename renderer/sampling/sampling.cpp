#include "renderer/sampling/sampling.h"

#include <algorithm>

#include "renderer/sampling/cdf_search.h"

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
    guide_.resize(cdf_.size());
    build_cdf_guide(cdf_.data(), pmf_.size(), guide_.data());
}

size_t Distribution1D::sample(float u) const {
    // First i with cdf_[i + 1] > u, skipping zero-probability entries.
    // (cdf_[0] = 0 <= u, so the search over the whole table finds the same entry.)
    const double* it = guided_upper_bound(cdf_.data(), pmf_.size(), guide_.data(), double(u));
    size_t i = it == cdf_.data() ? 0 : static_cast<size_t>(it - cdf_.data()) - 1;
    i = std::min(i, pmf_.size() - 1);
    while (pmf_[i] == 0.0f && i > 0) --i;  // only reachable through rounding at the ends
    return i;
}

}  // namespace ptcr
