#include "renderer/session/adaptive.h"

#include <algorithm>
#include <cmath>

#include "renderer/session/error_metrics.h"
#include "renderer/sampling/sampler.h"

namespace ptcr {

std::vector<uint32_t> adaptive_allocation(const FilmSnapshot& snap, uint64_t pass_spp,
                                          const AdaptiveSettings& settings, uint64_t pass_index) {
    const int w = snap.width, h = snap.height;
    const size_t n = size_t(w) * size_t(h);
    std::vector<uint32_t> out(n, static_cast<uint32_t>(pass_spp));
    if (n == 0 || snap.variance.size() < n || snap.counts.size() < n) return out;
    // Per-sample relative variance: variance of the mean times the count, over lum^2 + eps.
    std::vector<double> s(n), smooth(n);
    for (size_t i = 0; i < n; ++i) {
        const double lum = 0.2126 * double(snap.rgb[3 * i]) + 0.7152 * double(snap.rgb[3 * i + 1]) +
                           0.0722 * double(snap.rgb[3 * i + 2]);
        s[i] = double(snap.variance[i]) * double(snap.counts[i]) / (lum * lum + kRelMseEpsilon);
    }
    // Smooth over 3x3 so one unlucky pixel's estimate does not decide its own budget alone.
    double total = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double sum = 0;
            int cnt = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                    sum += s[size_t(yy) * w + xx];
                    ++cnt;
                }
            const size_t i = size_t(y) * w + x;
            smooth[i] = std::sqrt(std::max(0.0, sum / cnt));
            total += smooth[i];
        }
    const double frac = std::clamp(double(settings.min_fraction), 0.0, 1.0);
    const uint64_t floor_spp = static_cast<uint64_t>(std::floor(frac * double(pass_spp)));
    const double spare = double(pass_spp - floor_spp) * double(n);
    for (size_t i = 0; i < n; ++i) {
        const double share = total > 0 ? smooth[i] / total : 1.0 / double(n);
        const double want = double(floor_spp) + spare * share;
        // Deterministic dithered rounding: the expected count is `want`.
        const double u = double(mix64(mix64(i) ^ (pass_index * 0x9e3779b97f4a7c15ull)) >> 11) * 0x1p-53;
        out[i] = static_cast<uint32_t>(std::min(1e9, std::floor(want + u)));
    }
    return out;
}

}  // namespace ptcr
