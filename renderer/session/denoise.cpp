#include "renderer/session/denoise.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace ptcr {

namespace {

// Demodulation divides by max(albedo, kAlbedoFloor) per channel: a near-black albedo would
// amplify its pixel's noise up to 50x and carry it to neighbours as colour that the raw image
// does not have (the speckle of the earlier version, which left channels under 0.02 alone).
constexpr float kAlbedoFloor = 0.1f;

// Owen-scrambled Sobol points converge faster than independent samples, so the film's sample
// variance overstates their error (by 8x at 16 spp on the Cornell box, tests/renderer/session/
// test_accuracy.cpp): the edge-stopping noise level is taken as a quarter of it, which halved
// the denoised relMSE of a 4-spp Cornell box (0.0355 -> 0.0137 at 128x128).
constexpr float kSobolVarianceScale = 0.25f;

// exp(-x) for x >= 0 from 2^t = 2^floor(t) * 2^frac(t): a degree-5 polynomial for 2^frac,
// relative error below 2e-4, no library call. This file is compiled with -fno-trapping-math
// (renderer/CMakeLists.txt), without which GCC vectorizes neither the clamp nor the floor.
inline float exp_neg(float x) {
    const float t = -std::min(x, 80.0f) * 1.44269504f;  // in [-115.4, 0]
    const float fi = std::floor(t);
    const float f = t - fi;
    const float p = 1.0f + f * (0.693147181f + f * (0.240226507f + f * (0.0555041087f + f * (0.00961812911f + f * 0.00133335581f))));
    return p * std::bit_cast<float>(static_cast<uint32_t>(static_cast<int32_t>(fi) + 127) << 23);
}

// The image as planes (one float array per quantity), so each filter tap is a contiguous
// run along a row.
struct Planes {
    std::vector<float> r, g, b, var;
    void resize(size_t n) {
        r.resize(n), g.resize(n), b.resize(n), var.resize(n);
    }
};

// Geometry guides: unit normal (0 where nothing was hit), depth (-1 where nothing was hit: the
// hit mask is depth >= 0) and the per-pixel terms of the depth weight's scale
// (sigma_z * gradient * distance + eps(depth)); inv_zden[level]: its inverse at the level's
// distance 2^level, made when first needed.
struct Guides {
    std::vector<float> nx, ny, nz, depth, z_grad, z_eps;
    std::vector<std::vector<float>> inv_zden;
};

void make_guides(const AovImages& a, int w, int h, float sigma_z, Guides& g) {
    const size_t n = size_t(w) * size_t(h);
    g.nx.resize(n), g.ny.resize(n), g.nz.resize(n);
    g.depth.resize(n), g.z_grad.resize(n), g.z_eps.resize(n);
    for (auto& z : g.inv_zden) z.clear();
    const bool have = a.width == w && a.height == h && a.normal.size() >= 3 * n && a.depth.size() >= n &&
                      a.coverage.size() >= n;  // else every pixel counts as background: luminance weights only
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) {
        g.nx[i] = g.ny[i] = g.nz[i] = g.z_grad[i] = 0.0f;
        g.depth[i] = -1.0f;
        g.z_eps[i] = 1.0f;
        if (!have) continue;
        Vec3 v(a.normal[3 * i], a.normal[3 * i + 1], a.normal[3 * i + 2]);
        const float l = glm::length(v);
        if (!(a.coverage[i] >= 0.5f) || !(l > 1e-6f) || !std::isfinite(l) || !std::isfinite(a.depth[i])) continue;
        v /= l;
        g.nx[i] = v.x, g.ny[i] = v.y, g.nz[i] = v.z;
        g.depth[i] = std::max(0.0f, a.depth[i]);
    }
    if (!have) return;
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            if (g.depth[i] < 0.0f) continue;
            float gr = 0.0f;
            // The smaller one-sided difference on each axis, so a silhouette does not widen it.
            for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
                float best = 1e30f;
                for (int sgn : {-1, 1}) {
                    const int xx = x + sgn * dx, yy = y + sgn * dy;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                    const size_t j = size_t(yy) * w + xx;
                    if (g.depth[j] >= 0.0f) best = std::min(best, std::fabs(g.depth[j] - g.depth[i]));
                }
                if (best < 1e30f) gr = std::max(gr, best);
            }
            g.z_grad[i] = sigma_z * gr;
            g.z_eps[i] = 1e-4f * g.depth[i] + 1e-6f;
        }
}

// The filter works on chunks of a row, so that a chunk's planes stay in the L1 cache across
// the eight taps of a level (whole 1280-pixel rows of ~20 planes do not fit).
constexpr int kChunk = 256;

// Accumulators of one chunk of an output row, and the luminance of its pixels.
struct ChunkSums {
    alignas(64) float r[kChunk], g[kChunk], b[kChunk], w[kChunk], v[kChunk], lum[kChunk];
};

// Everything one tap reads: pixel p at index `row + x`, its neighbour q at `row + x + off`.
// inv_zden: 1 / (depth scale at this level's distance), per pixel p.
struct Tap {
    const float *r, *g, *b, *var, *inv_sd;
    const float *nx, *ny, *nz, *depth, *inv_zden;
    float normal_k;
};

// One tap of the edge-stopping filter over the pixels [x0, x1) of a row (sums indexed from
// `c0`): weight = kernel * exp(-(luminance difference in noise units + normal and depth
// terms)), zero across a hit/background boundary. The one hot loop of the denoiser: compiled
// for AVX2 as well, and picked at run time.
__attribute__((target_clones("arch=x86-64-v3", "default")))
void tap_row(const Tap& t, ChunkSums& s, int c0, size_t row, ptrdiff_t off, int x0, int x1, float kernel) {
    const float kn = t.normal_k;
    // Restrict-qualified row pointers (p's row, q's row) so the loop vectorizes.
    const size_t qrow = size_t(ptrdiff_t(row) + off);
    const float *__restrict r = t.r + qrow, *__restrict g = t.g + qrow, *__restrict b = t.b + qrow;
    const float *__restrict lp = s.lum - c0, *__restrict vq = t.var + qrow;
    const float *__restrict ip = t.inv_sd + row, *__restrict iq = t.inv_sd + qrow;
    const float *__restrict nxp = t.nx + row, *__restrict nyp = t.ny + row, *__restrict nzp = t.nz + row;
    const float *__restrict nxq = t.nx + qrow, *__restrict nyq = t.ny + qrow, *__restrict nzq = t.nz + qrow;
    const float *__restrict zp = t.depth + row, *__restrict zq = t.depth + qrow;
    const float *__restrict izd = t.inv_zden + row;
    float *__restrict sr = s.r - c0, *__restrict sg = s.g - c0, *__restrict sb = s.b - c0;
    float *__restrict sw = s.w - c0, *__restrict sv = s.v - c0;
#pragma omp simd
    for (int x = x0; x < x1; ++x) {
        const float mp = zp[x] >= 0.0f ? 1.0f : 0.0f, mq = zq[x] >= 0.0f ? 1.0f : 0.0f;
        const float mm = mp * mq;
        const float dot = nxp[x] * nxq[x] + nyp[x] * nyq[x] + nzp[x] * nzq[x];
        const float dz = std::fabs(zp[x] - zq[x]);
        const float lq = 0.2126f * r[x] + 0.7152f * g[x] + 0.0722f * b[x];
        float e = std::fabs(lq - lp[x]) * std::max(ip[x], iq[x]);
        e += mm * (kn * (1.0f - dot) + dz * izd[x]);
        const float same = kernel * (1.0f - std::fabs(mp - mq));
        const float wgt = same * exp_neg(e);
        sr[x] += wgt * r[x];
        sg[x] += wgt * g[x];
        sb[x] += wgt * b[x];
        sw[x] += wgt;
        sv[x] += wgt * wgt * vq[x];
    }
}

// The [1 2 1]/4 blur of the variance over 3x3 (clamped borders), then per pixel the inverse
// noise level 1 / (sigma_c sqrt(blurred) + 1e-4). Vertical sums go to a row buffer, so the
// pass reads the variance and writes the result once (memory bandwidth is what limits it).
__attribute__((target_clones("arch=x86-64-v3", "default")))
void noise_level(const std::vector<float>& var, float sig_c, std::vector<float>& inv_sd, int w, int h) {
#pragma omp parallel
    {
        std::vector<float> col(size_t(w) + 2);
#pragma omp for schedule(static)
        for (int y = 0; y < h; ++y) {
            const float *__restrict a = &var[size_t(std::max(y - 1, 0)) * w], *__restrict c = &var[size_t(y) * w],
                        *__restrict d = &var[size_t(std::min(y + 1, h - 1)) * w];
            float* __restrict v = col.data() + 1;
            for (int x = 0; x < w; ++x) v[x] = 0.25f * (a[x] + 2.0f * c[x] + d[x]);
            v[-1] = v[0], v[w] = v[w - 1];
            float* __restrict o = &inv_sd[size_t(y) * w];
            for (int x = 0; x < w; ++x) o[x] = 1.0f / (sig_c * std::sqrt(0.25f * (v[x - 1] + 2.0f * v[x] + v[x + 1])) + 1e-4f);
        }
    }
}

// The depth term's inverse scale at distance `step`: 1 / (z_grad * step + z_eps).
void depth_scale(const Guides& g, int step, std::vector<float>& out) {
    const size_t n = g.z_grad.size();
    out.resize(n);
    const float fstep = float(step);
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) out[i] = 1.0f / (g.z_grad[i] * fstep + g.z_eps[i]);
}

// Per pixel, the range of plane `p` over the (2r+1)^2 neighbourhood (clamped at the borders):
// the denoised value is kept inside it, so filtering never invents a colour (or a brightness)
// that no raw pixel nearby has.
__attribute__((target_clones("arch=x86-64-v3", "default")))
void local_range(const std::vector<float>& p, int w, int h, int r, std::vector<float>& tlo, std::vector<float>& thi,
                 std::vector<float>& lo, std::vector<float>& hi) {
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        const float* __restrict a = &p[size_t(y) * w];
        float *__restrict ol = &tlo[size_t(y) * w], *__restrict oh = &thi[size_t(y) * w];
        for (int x = 0; x < w; ++x) ol[x] = oh[x] = a[x];
        for (int k = 1; k <= r; ++k) {
            // Neighbours at +-k: interior pixels in one vector loop, then the clamped borders.
            for (int x = 0; x + k < w; ++x) {
                ol[x] = ol[x] < a[x + k] ? ol[x] : a[x + k];
                oh[x] = oh[x] > a[x + k] ? oh[x] : a[x + k];
            }
            for (int x = k; x < w; ++x) {
                ol[x] = ol[x] < a[x - k] ? ol[x] : a[x - k];
                oh[x] = oh[x] > a[x - k] ? oh[x] : a[x - k];
            }
        }
    }
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        float *__restrict ol = &lo[size_t(y) * w], *__restrict oh = &hi[size_t(y) * w];
        const float *__restrict al = &tlo[size_t(y) * w], *__restrict ah = &thi[size_t(y) * w];
        for (int x = 0; x < w; ++x) ol[x] = al[x], oh[x] = ah[x];
        for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy) {
            if (yy == y) continue;
            const float *__restrict bl = &tlo[size_t(yy) * w], *__restrict bh = &thi[size_t(yy) * w];
            for (int x = 0; x < w; ++x) {
                ol[x] = ol[x] < bl[x] ? ol[x] : bl[x];
                oh[x] = oh[x] > bh[x] ? oh[x] : bh[x];
            }
        }
    }
}

// One à-trous level at `step`: `next` = the edge-stopping 3x3 filter of `cur`, chunk by chunk.
void atrous_level(const Tap& t, const Planes& cur, Planes& next, int w, int h, int step) {
    static constexpr float kH[3] = {0.25f, 0.5f, 0.25f};
    const int chunks = (w + kChunk - 1) / kChunk;
#pragma omp parallel
    {
        ChunkSums sums;
#pragma omp for schedule(static)
        for (int job = 0; job < h * chunks; ++job) {
            const int y = job / chunks;
            const int c0 = (job % chunks) * kChunk, c1 = std::min(w, c0 + kChunk);
            const size_t row = size_t(y) * w;
            // The centre tap, whose edge-stopping weight is 1.
            const float k0 = kH[1] * kH[1];
            for (int x = c0; x < c1; ++x) {
                const size_t p = row + size_t(x);
                sums.r[x - c0] = k0 * cur.r[p], sums.g[x - c0] = k0 * cur.g[p], sums.b[x - c0] = k0 * cur.b[p];
                sums.w[x - c0] = k0, sums.v[x - c0] = k0 * k0 * cur.var[p];
                sums.lum[x - c0] = 0.2126f * cur.r[p] + 0.7152f * cur.g[p] + 0.0722f * cur.b[p];
            }
            for (int j = -1; j <= 1; ++j) {
                const int yy = y + j * step;
                if (yy < 0 || yy >= h) continue;
                for (int i = -1; i <= 1; ++i) {
                    if (i == 0 && j == 0) continue;  // the centre: above
                    const int ox = i * step;
                    const int x0 = std::max(c0, -ox), x1 = std::min(c1, w - ox);
                    if (x0 < x1) tap_row(t, sums, c0, row, ptrdiff_t(j) * step * w + ox, x0, x1, kH[i + 1] * kH[j + 1]);
                }
            }
            for (int x = c0; x < c1; ++x) {
                const size_t p = row + size_t(x);
                // sums.w > 0: the pixel itself always has weight kH[1]^2.
                const float inv = 1.0f / sums.w[x - c0];
                next.r[p] = sums.r[x - c0] * inv;
                next.g[p] = sums.g[x - c0] * inv;
                next.b[p] = sums.b[x - c0] * inv;
                next.var[p] = sums.v[x - c0] * inv * inv;
            }
        }
    }
}

// Demodulation factors per channel: the (floored) albedo, or 1 without demodulation.
void make_factors(const AovImages& aovs, bool demodulate, size_t n, std::vector<float> (&factor)[3]) {
    for (auto& f : factor) f.resize(n);
    float *__restrict f0 = factor[0].data(), *__restrict f1 = factor[1].data(), *__restrict f2 = factor[2].data();
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) {
        float* f[3] = {f0, f1, f2};
        for (int c = 0; c < 3; ++c) {
            const float a = demodulate ? aovs.albedo[3 * i + size_t(c)] : 1.0f;
            f[c][i] = demodulate && std::isfinite(a) ? std::max(a, kAlbedoFloor) : 1.0f;
        }
    }
}

// Pixels with fewer than 2 samples have no variance estimate: they get the luminance variance
// of their 3x3 neighbourhood instead (as SVGF does for short histories).
void fill_missing_variance(const FilmSnapshot& snap, int w, int h, Planes& cur) {
    const size_t n = size_t(w) * size_t(h);
    if (snap.counts.size() < n && snap.min_spp >= 2) return;
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t p = size_t(y) * w + x;
            if (p < snap.counts.size() ? snap.counts[p] >= 2 : snap.min_spp >= 2) continue;
            double sum = 0, sum2 = 0;
            int cnt = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
                    const size_t q = size_t(yy) * w + xx;
                    const double l = 0.2126f * cur.r[q] + 0.7152f * cur.g[q] + 0.0722f * cur.b[q];
                    sum += l, sum2 += l * l, ++cnt;
                }
            const double m = sum / cnt;
            cur.var[p] = static_cast<float>(std::max(0.0, sum2 / cnt - m * m));
        }
}

}  // namespace

struct Denoiser::Workspace {
    std::vector<float> median_in, inv_sd, tlo, thi, lo, hi;
    std::vector<float> in[3], factor[3];  ///< sanitized input and demodulation factor, planar
    Planes cur, next;
    Guides guides;
    // What the guides and factors were made from: kept while the same guide images come back
    // (the viewer re-runs the filter on every parameter change and every new snapshot).
    std::shared_ptr<const AovImages> guide_src;
    int gw = -1, gh = -1;
    float g_sigma_z = -1.0f;
    bool g_demodulate = false;
};

Denoiser::Denoiser() : ws_(std::make_unique<Workspace>()) {}
Denoiser::~Denoiser() = default;
Denoiser::Denoiser(Denoiser&&) noexcept = default;
Denoiser& Denoiser::operator=(Denoiser&&) noexcept = default;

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

std::vector<float> denoise(const FilmSnapshot& snap, const DenoiseSettings& s) {
    std::vector<float> out;
    Denoiser().run(snap, s, out);
    return out;
}

std::vector<float> denoise(const FilmSnapshot& snap, const AovImages& aovs, const DenoiseSettings& s) {
    return Denoiser().run(snap, aovs, s);
}

std::vector<float> Denoiser::run(const FilmSnapshot& snap, const DenoiseSettings& s) {
    std::vector<float> out;
    run(snap, s, out);
    return out;
}

void Denoiser::run(const FilmSnapshot& snap, const DenoiseSettings& s, std::vector<float>& out) {
    run_impl(snap, snap.guide_images(), snap.guides, s, out);
}

std::vector<float> Denoiser::run(const FilmSnapshot& snap, const AovImages& aovs, const DenoiseSettings& s) {
    std::vector<float> out;
    run(snap, aovs, s, out);
    return out;
}

void Denoiser::run(const FilmSnapshot& snap, const AovImages& aovs, const DenoiseSettings& s, std::vector<float>& out) {
    run_impl(snap, aovs, nullptr, s, out);
}

void Denoiser::run_impl(const FilmSnapshot& snap, const AovImages& aovs, const std::shared_ptr<const AovImages>& held,
                        const DenoiseSettings& s, std::vector<float>& out) {
    const int w = snap.width, h = snap.height;
    const size_t n = size_t(w) * size_t(h);
    if (n == 0 || snap.rgb.size() < 3 * n) {
        out = snap.rgb;
        return;
    }
    Workspace& ws = *ws_;
    // Guides and demodulation factors: rebuilt unless they come from the same guide images
    // (held, so the identity is sound) with the same settings.
    const float sigma_z = std::max(1e-3f, s.sigma_depth);
    const bool demodulate = s.demodulate && aovs.width == w && aovs.height == h && aovs.albedo.size() >= 3 * n;
    const bool cached = held && ws.guide_src == held && ws.gw == w && ws.gh == h && ws.g_sigma_z == sigma_z &&
                        ws.g_demodulate == demodulate;
    Guides& g = ws.guides;
    if (!cached) {
        ws.guide_src.reset();
        make_guides(aovs, w, h, sigma_z, g);
        make_factors(aovs, demodulate, n, ws.factor);
        ws.guide_src = held;
        ws.gw = w, ws.gh = h, ws.g_sigma_z = sigma_z, ws.g_demodulate = demodulate;
    }

    // The input, finite, optionally through the median; planar copies for the range and blend.
    const float* src = snap.rgb.data();
    if (s.median > 0.0f) {
        ws.median_in.resize(3 * n);
#pragma omp parallel for schedule(static)
        for (size_t i = 0; i < 3 * n; ++i) ws.median_in[i] = std::isfinite(snap.rgb[i]) ? snap.rgb[i] : 0.0f;
        ws.median_in = median_3x3(ws.median_in, w, h, std::min(1.0f, s.median));
        src = ws.median_in.data();
    }
    for (auto& p : ws.in) p.resize(n);
    Planes& cur = ws.cur;
    Planes& next = ws.next;
    cur.resize(n), next.resize(n);
    const float var_scale = snap.sampler == SamplerKind::Sobol ? kSobolVarianceScale : 1.0f;
    const bool have_var = snap.variance.size() >= n;
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) {
        float v[3];
        for (int c = 0; c < 3; ++c) {
            const float x = src[3 * i + size_t(c)];
            v[c] = std::isfinite(x) ? x : 0.0f;
            ws.in[c][i] = v[c];
        }
        const float fr = ws.factor[0][i], fg = ws.factor[1][i], fb = ws.factor[2][i];
        cur.r[i] = v[0] / fr;
        cur.g[i] = v[1] / fg;
        cur.b[i] = v[2] / fb;
        const float fl = std::max(1e-3f, 0.2126f * fr + 0.7152f * fg + 0.0722f * fb);
        const float var = have_var ? snap.variance[i] * var_scale : 0.0f;
        cur.var[i] = std::isfinite(var) ? std::max(0.0f, var) / (fl * fl) : 0.0f;
    }
    fill_missing_variance(snap, w, h, cur);

    // À-trous levels with the 3x3 B-spline kernel [1 2 1]/4 (per axis) at steps 1, 2, 4, ...
    const float sig_c = std::max(1e-3f, s.sigma_color);
    ws.inv_sd.resize(n);
    const int levels = std::clamp(s.iterations, 0, 12);
    if (g.inv_zden.size() < size_t(levels)) g.inv_zden.resize(size_t(levels));
    for (int it = 0; it < levels; ++it) {
        const int step = 1 << it;
        // The noise level of each pixel: its variance prefiltered over 3x3 (as in SVGF), so a
        // pixel whose few samples happened to agree still has one. The weight uses the smaller
        // noise level of the pair (the larger inverse): a noisy pixel next to a clean bright one
        // (an emitter's edge, a firefly) does not take its light.
        noise_level(cur.var, sig_c, ws.inv_sd, w, h);
        std::vector<float>& izd = g.inv_zden[size_t(it)];
        if (izd.size() != n) depth_scale(g, step, izd);  // kept with the guides
        const Tap t{cur.r.data(), cur.g.data(), cur.b.data(), cur.var.data(), ws.inv_sd.data(),
                    g.nx.data(), g.ny.data(), g.nz.data(), g.depth.data(), izd.data(), s.sigma_normal};
        atrous_level(t, cur, next, w, h, step);
        std::swap(cur, next);
    }

    // Remodulate, keep each channel within the raw 5x5 range, blend with the input.
    out.resize(3 * n);
    ws.tlo.resize(n), ws.thi.resize(n), ws.lo.resize(n), ws.hi.resize(n);
    const float k = std::clamp(s.strength, 0.0f, 1.0f);
    const std::vector<float>* filtered[3] = {&cur.r, &cur.g, &cur.b};
    for (int c = 0; c < 3; ++c) {
        local_range(ws.in[c], w, h, 2, ws.tlo, ws.thi, ws.lo, ws.hi);
        const float *__restrict f = filtered[c]->data(), *__restrict fac = ws.factor[size_t(c)].data();
        const float *__restrict in = ws.in[c].data(), *__restrict lo = ws.lo.data(), *__restrict hi = ws.hi.data();
        float* o = out.data();
#pragma omp parallel for schedule(static)
        for (size_t i = 0; i < n; ++i) {
            const float v = std::clamp(f[i] * fac[i], lo[i], hi[i]);
            o[3 * i + size_t(c)] = in[i] + k * (v - in[i]);
        }
    }
}

}  // namespace ptcr
