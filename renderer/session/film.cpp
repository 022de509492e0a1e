#include "renderer/session/film.h"

#include <algorithm>
#include <limits>

namespace ptcr {

Film::Film(int width, int height) : width_(width), height_(height) {
    pixels_.resize(static_cast<size_t>(width) * static_cast<size_t>(height));
}

void Film::clear() { std::fill(pixels_.begin(), pixels_.end(), FilmPixel{}); }

Vec3d Film::mean(int x, int y) const {
    const FilmPixel& p = pixel(x, y);
    if (p.count == 0) return Vec3d(0.0);
    double n = static_cast<double>(p.count);
    return {p.sum[0] / n, p.sum[1] / n, p.sum[2] / n};
}

double Film::variance_of_mean(int x, int y, int c) const {
    const FilmPixel& p = pixel(x, y);
    if (p.count < 2) return 0.0;
    double n = static_cast<double>(p.count);
    double m = p.sum[c] / n;
    double var = (p.sum_sq[c] - n * m * m) / (n - 1.0);
    return std::max(0.0, var) / n;
}

const AovImages& FilmSnapshot::guide_images() const {
    static const AovImages kNone;
    return guides ? *guides : kNone;
}

std::shared_ptr<const AovImages> Film::guides() const {
    auto out = std::make_shared<AovImages>();
    AovImages& g = *out;
    const size_t n = pixels_.size();
    g.width = width_;
    g.height = height_;
    g.albedo.resize(3 * n);
    g.normal.resize(3 * n);
    g.position.resize(3 * n);
    g.depth.resize(n);
    g.coverage.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const FilmPixel& p = pixels_[i];
        const float inv = p.count ? static_cast<float>(1.0 / static_cast<double>(p.count)) : 0.0f;
        const float inv_hits = p.hits > 0.0f ? 1.0f / p.hits : 0.0f;
        for (int c = 0; c < 3; ++c) {
            g.albedo[3 * i + c] = p.albedo[c] * inv;
            g.normal[3 * i + c] = p.normal[c] * inv;
            g.position[3 * i + c] = p.position[c] * inv_hits;
        }
        g.depth[i] = p.depth * inv_hits;
        g.coverage[i] = p.hits * inv;
    }
    return out;
}

void Film::snapshot(FilmSnapshot& out, bool with_guides) const {
    out.width = width_;
    out.height = height_;
    const size_t n = pixels_.size();
    out.rgb.resize(3 * n);
    out.variance.resize(n);
    out.counts.resize(n);
    uint64_t min_spp = n ? std::numeric_limits<uint64_t>::max() : 0;
    double total = 0;
    for (size_t i = 0; i < n; ++i) {
        const FilmPixel& p = pixels_[i];
        min_spp = std::min(min_spp, p.count);
        total += static_cast<double>(p.count);
        out.counts[i] = static_cast<uint32_t>(std::min<uint64_t>(p.count, 0xffffffffu));
        if (p.count == 0) {
            out.rgb[3 * i] = out.rgb[3 * i + 1] = out.rgb[3 * i + 2] = 0.0f;
            out.variance[i] = 0.0f;
            continue;
        }
        double cnt = static_cast<double>(p.count);
        for (int c = 0; c < 3; ++c) out.rgb[3 * i + c] = static_cast<float>(p.sum[c] / cnt);
        double lum_mean = (0.2126 * p.sum[0] + 0.7152 * p.sum[1] + 0.0722 * p.sum[2]) / cnt;
        double lum_var = p.count > 1 ? std::max(0.0, (p.sum_lum_sq - cnt * lum_mean * lum_mean) / (cnt - 1.0)) / cnt : 0.0;
        out.variance[i] = static_cast<float>(lum_var);
    }
    out.min_spp = min_spp;
    out.mean_spp = n ? total / static_cast<double>(n) : 0.0;
    if (with_guides) out.guides = guides();
}

}  // namespace ptcr
