#include "renderer/session/denoise.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

namespace {
float luminance(const float* c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

struct Guide {
    bool have = false;
    std::vector<Vec3> normal;    // unit, or 0 where nothing was hit
    std::vector<float> depth;    // 0 where nothing was hit
    std::vector<float> dgrad;    // local depth gradient magnitude (per pixel step)
    std::vector<uint8_t> hit;
};

Guide make_guide(const AovImages& a, int w, int h) {
    Guide g;
    const size_t n = size_t(w) * size_t(h);
    if (a.width != w || a.height != h || a.normal.size() < 3 * n || a.depth.size() < n || a.coverage.size() < n) return g;
    g.have = true;
    g.normal.resize(n);
    g.depth = a.depth;
    g.dgrad.assign(n, 0.0f);
    g.hit.resize(n);
    for (size_t i = 0; i < n; ++i) {
        Vec3 v(a.normal[3 * i], a.normal[3 * i + 1], a.normal[3 * i + 2]);
        float l = glm::length(v);
        g.normal[i] = l > 1e-6f ? v / l : Vec3(0.0f);
        g.hit[i] = a.coverage[i] >= 0.5f;
    }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            size_t i = size_t(y) * w + x;
            if (!g.hit[i]) continue;
            float gr = 0.0f;
            // The smaller one-sided difference on each axis, so a silhouette does not widen it.
            for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
                float best = 1e30f;
                for (int sgn : {-1, 1}) {
                    int xx = x + sgn * dx, yy = y + sgn * dy;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                    size_t j = size_t(yy) * w + xx;
                    if (g.hit[j]) best = std::min(best, std::fabs(g.depth[j] - g.depth[i]));
                }
                if (best < 1e30f) gr = std::max(gr, best);
            }
            g.dgrad[i] = gr;
        }
    return g;
}
}  // namespace

std::vector<float> median_3x3(const std::vector<float>& rgb, int w, int h, float strength) {
    std::vector<float> out(rgb.size());
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < 3; ++c) {
                float v[9];
                int k = 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
                        v[k++] = rgb[3 * (size_t(yy) * w + xx) + c];
                    }
                std::nth_element(v, v + 4, v + 9);
                const size_t i = 3 * (size_t(y) * w + x) + c;
                out[i] = rgb[i] + strength * (v[4] - rgb[i]);
            }
        }
    return out;
}

std::vector<float> denoise(const FilmSnapshot& snap, const AovImages& aovs, const DenoiseSettings& s) {
    const int w = snap.width, h = snap.height;
    const size_t n = size_t(w) * size_t(h);
    std::vector<float> input = snap.rgb;
    if (n == 0 || input.size() < 3 * n) return input;
    for (float& v : input)
        if (!std::isfinite(v)) v = 0.0f;
    if (s.median > 0.0f) input = median_3x3(input, w, h, std::min(1.0f, s.median));
    const Guide g = make_guide(aovs, w, h);

    // Demodulate: divide by the albedo (channels with almost no albedo are left as they are).
    std::vector<float> factor(3 * n, 1.0f);
    if (s.demodulate && g.have && aovs.albedo.size() >= 3 * n)
        for (size_t i = 0; i < 3 * n; ++i)
            if (aovs.albedo[i] > 0.02f) factor[i] = aovs.albedo[i];
    std::vector<float> cur(3 * n), var(n, 0.0f);
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) cur[3 * i + c] = input[3 * i + c] / factor[3 * i + c];
        const float fl = std::max(1e-3f, luminance(&factor[3 * i]));
        var[i] = i < snap.variance.size() ? std::max(0.0f, snap.variance[i]) / (fl * fl) : 0.0f;
    }

    // Pixels with fewer than 2 samples have no variance estimate: use the luminance variance
    // of their 3x3 neighbourhood instead (as SVGF does for short histories).
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t p = size_t(y) * w + x;
            if (p < snap.counts.size() ? snap.counts[p] >= 2 : snap.min_spp >= 2) continue;
            double sum = 0, sum2 = 0;
            int cnt = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
                    const double l = luminance(&cur[3 * (size_t(yy) * w + xx)]);
                    sum += l, sum2 += l * l, ++cnt;
                }
            const double m = sum / cnt;
            var[p] = static_cast<float>(std::max(0.0, sum2 / cnt - m * m));
        }

    static constexpr float kH[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};
    std::vector<float> next(3 * n), next_var(n);
    const float sig_c = std::max(1e-3f, s.sigma_color), sig_z = std::max(1e-3f, s.sigma_depth);
    std::vector<float> sdev(n);
    for (int it = 0; it < std::clamp(s.iterations, 0, 12); ++it) {
        const int step = 1 << it;
        // The noise level of each pixel: its variance prefiltered over 3x3 (as in SVGF), so a
        // pixel whose few samples happened to agree still has one.
#pragma omp parallel for schedule(static)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                float sum = 0, ws = 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int xx = x + dx, yy = y + dy;
                        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                        const float k = (dx ? 0.5f : 1.0f) * (dy ? 0.5f : 1.0f);
                        sum += k * var[size_t(yy) * w + xx];
                        ws += k;
                    }
                sdev[size_t(y) * w + x] = std::sqrt(sum / ws);
            }
#pragma omp parallel for schedule(static)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const size_t p = size_t(y) * w + x;
                const float lp = luminance(&cur[3 * p]);
                float sum[3] = {0, 0, 0}, wsum = 0, vsum = 0;
                for (int j = -2; j <= 2; ++j) {
                    const int yy = y + j * step;
                    if (yy < 0 || yy >= h) continue;
                    for (int i = -2; i <= 2; ++i) {
                        const int xx = x + i * step;
                        if (xx < 0 || xx >= w) continue;
                        const size_t q = size_t(yy) * w + xx;
                        float wgt = kH[i + 2] * kH[j + 2];
                        if (q != p) {
                            // Against the smaller of the two noise levels: a noisy pixel next
                            // to a clean bright one (an emitter's edge) does not take its light.
                            const float sd = sig_c * std::min(sdev[p], sdev[q]) + 1e-4f;
                            wgt *= std::exp(-std::fabs(luminance(&cur[3 * q]) - lp) / sd);
                            if (g.have) {
                                if (g.hit[p] != g.hit[q]) continue;
                                if (g.hit[p]) {
                                    wgt *= std::pow(std::max(0.0f, glm::dot(g.normal[p], g.normal[q])), s.sigma_normal);
                                    const float dist = static_cast<float>(std::max(std::abs(i), std::abs(j)) * step);
                                    wgt *= std::exp(-std::fabs(g.depth[p] - g.depth[q]) /
                                                    (sig_z * g.dgrad[p] * dist + 1e-4f * g.depth[p] + 1e-6f));
                                }
                            }
                        }
                        if (!(wgt > 0.0f)) continue;
                        for (int c = 0; c < 3; ++c) sum[c] += wgt * cur[3 * q + c];
                        wsum += wgt;
                        vsum += wgt * wgt * var[q];
                    }
                }
                for (int c = 0; c < 3; ++c) next[3 * p + c] = sum[c] / wsum;  // wsum > 0: p itself
                next_var[p] = vsum / (wsum * wsum);
            }
        std::swap(cur, next);
        std::swap(var, next_var);
    }
    std::vector<float> out(3 * n);
    const float k = std::clamp(s.strength, 0.0f, 1.0f);
    for (size_t i = 0; i < 3 * n; ++i) out[i] = input[i] + k * (cur[i] * factor[i] - input[i]);
    return out;
}

}  // namespace ptcr
