#pragma once
// Inverting a tabulated CDF in expected constant time: a guide table (the cutpoint method of
// Chen & Asau, 1974) stores for each of n equal steps of u the last CDF entry at or below the
// step's start, so the search for u only looks between two neighbouring guide entries. The
// result is exactly std::upper_bound's over the whole table (a range that rounding could make
// wrong falls back to the full search), so sampling through it gives the same values; it only
// avoids ~log2(n) dependent cache misses per sample (a 512x256 sky, 400k emissive triangles).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ptcr {

/// guide[k], k in [0, n]: the last i with cdf[i] <= k / n, for a CDF of n + 1 non-decreasing
/// entries starting at 0.
inline void build_cdf_guide(const double* cdf, size_t n, uint32_t* guide) {
    size_t i = 0;
    for (size_t k = 0; k <= n; ++k) {
        const double target = double(k) / double(n);
        while (i + 1 <= n && cdf[i + 1] <= target) ++i;
        guide[k] = static_cast<uint32_t>(i);
    }
}

/// std::upper_bound(cdf, cdf + n + 1, u), through the guide.
inline const double* guided_upper_bound(const double* cdf, size_t n, const uint32_t* guide, double u) {
    const double t = u * double(n);
    const size_t k = t > 0.0 ? (t < double(n) ? static_cast<size_t>(t) : n - 1) : 0;
    const size_t lo = guide[k], hi = std::min(size_t(guide[k + 1]) + 2, n + 1);
    if (!(cdf[lo] <= u) || (hi < n + 1 && cdf[hi - 1] <= u)) return std::upper_bound(cdf, cdf + n + 1, u);
    return std::upper_bound(cdf + lo, cdf + hi, u);
}

}  // namespace ptcr
