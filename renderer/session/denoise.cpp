#include "renderer/session/denoise.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace ptcr {

namespace {
float luminance(const float* c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }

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
    std::vector<float> r, g, b, lum, var;
    void resize(size_t n) {
        r.resize(n), g.resize(n), b.resize(n), lum.resize(n), var.resize(n);
    }
};

// Geometry guides: unit normal (0 where nothing was hit), hit mask, depth and the per-pixel
// terms of the depth weight's scale (sigma_z * gradient * distance + eps(depth)).
struct Guides {
    std::vector<float> nx, ny, nz, mask, depth, z_grad, z_eps;
};

void make_guides(const AovImages& a, int w, int h, float sigma_z, Guides& g) {
    const size_t n = size_t(w) * size_t(h);
    g.nx.resize(n), g.ny.resize(n), g.nz.resize(n), g.mask.resize(n);
    g.depth.resize(n), g.z_grad.resize(n), g.z_eps.resize(n);
    const bool have = a.width == w && a.height == h && a.normal.size() >= 3 * n && a.depth.size() >= n &&
                      a.coverage.size() >= n;  // else every pixel counts as background: luminance weights only
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) {
        g.nx[i] = g.ny[i] = g.nz[i] = g.mask[i] = g.depth[i] = g.z_grad[i] = 0.0f;
        g.z_eps[i] = 1.0f;
        if (!have) continue;
        Vec3 v(a.normal[3 * i], a.normal[3 * i + 1], a.normal[3 * i + 2]);
        const float l = glm::length(v);
        if (!(a.coverage[i] >= 0.5f) || !(l > 1e-6f) || !std::isfinite(l) || !std::isfinite(a.depth[i])) continue;
        v /= l;
        g.nx[i] = v.x, g.ny[i] = v.y, g.nz[i] = v.z;
        g.mask[i] = 1.0f;
        g.depth[i] = a.depth[i];
    }
    if (!have) return;
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            if (g.mask[i] == 0.0f) continue;
            float gr = 0.0f;
            // The smaller one-sided difference on each axis, so a silhouette does not widen it.
            for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
                float best = 1e30f;
                for (int sgn : {-1, 1}) {
                    const int xx = x + sgn * dx, yy = y + sgn * dy;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                    const size_t j = size_t(yy) * w + xx;
                    if (g.mask[j] != 0.0f) best = std::min(best, std::fabs(g.depth[j] - g.depth[i]));
                }
                if (best < 1e30f) gr = std::max(gr, best);
            }
            g.z_grad[i] = sigma_z * gr;
            g.z_eps[i] = 1e-4f * g.depth[i] + 1e-6f;
        }
}

// Row accumulators of one output row.
struct RowSums {
    std::vector<float> r, g, b, w, v;
    explicit RowSums(int n) : r(size_t(n)), g(size_t(n)), b(size_t(n)), w(size_t(n)), v(size_t(n)) {}
    // Starts the sums with the centre tap, whose edge-stopping weight is 1.
    void start(const float* pr, const float* pg, const float* pb, const float* pv, float k, int n) {
        for (int x = 0; x < n; ++x) {
            r[size_t(x)] = k * pr[x], g[size_t(x)] = k * pg[x], b[size_t(x)] = k * pb[x];
            w[size_t(x)] = k, v[size_t(x)] = k * k * pv[x];
        }
    }
};

// Everything one tap reads: pixel p at index `row + x`, its neighbour q at `row + x + off`.
struct Tap {
    const float *r, *g, *b, *lum, *var, *inv_sd;
    const float *nx, *ny, *nz, *mask, *depth, *z_grad, *z_eps;
    float normal_k;
};

// One tap of the edge-stopping filter over the pixels [x0, x1) of a row: weight = kernel *
// exp(-(luminance difference in noise units + normal and depth terms)), zero across a
// hit/background boundary. The one hot loop of the denoiser: compiled for AVX2 as well, and
// picked at run time.
__attribute__((target_clones("avx2", "default")))
void tap_row(const Tap& t, RowSums& s, size_t row, ptrdiff_t off, int x0, int x1, float kernel, float dist) {
    const float kn = t.normal_k;
    // Restrict-qualified row pointers (p's row, q's row) so the loop vectorizes.
    const size_t qrow = size_t(ptrdiff_t(row) + off);
    const float *__restrict r = t.r + qrow, *__restrict g = t.g + qrow, *__restrict b = t.b + qrow;
    const float *__restrict lp = t.lum + row, *__restrict lq = t.lum + qrow, *__restrict vq = t.var + qrow;
    const float *__restrict ip = t.inv_sd + row, *__restrict iq = t.inv_sd + qrow;
    const float *__restrict nxp = t.nx + row, *__restrict nyp = t.ny + row, *__restrict nzp = t.nz + row;
    const float *__restrict nxq = t.nx + qrow, *__restrict nyq = t.ny + qrow, *__restrict nzq = t.nz + qrow;
    const float *__restrict mp = t.mask + row, *__restrict mq = t.mask + qrow;
    const float *__restrict zp = t.depth + row, *__restrict zq = t.depth + qrow;
    const float *__restrict zg = t.z_grad + row, *__restrict ze = t.z_eps + row;
    float *__restrict sr = s.r.data(), *__restrict sg = s.g.data(), *__restrict sb = s.b.data();
    float *__restrict sw = s.w.data(), *__restrict sv = s.v.data();
#pragma omp simd
    for (int x = x0; x < x1; ++x) {
        const float mm = mp[x] * mq[x];
        const float dot = nxp[x] * nxq[x] + nyp[x] * nyq[x] + nzp[x] * nzq[x];
        const float dz = std::fabs(zp[x] - zq[x]);
        float e = std::fabs(lq[x] - lp[x]) * std::max(ip[x], iq[x]);
        e += mm * (kn * (1.0f - dot) + dz / (zg[x] * dist + ze[x]));
        const float same = kernel * (1.0f - std::fabs(mp[x] - mq[x]));  // masks are 0 or 1
        const float wgt = same * exp_neg(e);
        sr[x] += wgt * r[x];
        sg[x] += wgt * g[x];
        sb[x] += wgt * b[x];
        sw[x] += wgt;
        sv[x] += wgt * wgt * vq[x];
    }
}

// Separable [1 2 1]/4 blur of `in` (clamped borders) into `out`, through `tmp`.
void blur3(const std::vector<float>& in, std::vector<float>& tmp, std::vector<float>& out, int w, int h) {
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        const float* a = &in[size_t(y) * w];
        float* o = &tmp[size_t(y) * w];
        for (int x = 0; x < w; ++x) o[x] = 0.25f * (a[std::max(x - 1, 0)] + 2.0f * a[x] + a[std::min(x + 1, w - 1)]);
    }
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        const float *a = &tmp[size_t(std::max(y - 1, 0)) * w], *c = &tmp[size_t(y) * w],
                    *d = &tmp[size_t(std::min(y + 1, h - 1)) * w];
        float* o = &out[size_t(y) * w];
        for (int x = 0; x < w; ++x) o[x] = 0.25f * (a[x] + 2.0f * c[x] + d[x]);
    }
}

// Per channel, the range of `rgb` over the (2r+1)^2 neighbourhood of each pixel: the denoised
// value is kept inside it, so filtering never invents a colour (or a brightness) that no raw
// pixel nearby has.
void local_range(const std::vector<float>& rgb, int w, int h, int r, std::vector<float>& tlo, std::vector<float>& thi,
                 std::vector<float>& lo, std::vector<float>& hi) {
    const size_t n = size_t(w) * size_t(h);
    tlo.resize(3 * n), thi.resize(3 * n);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                float a = 1e30f, b = -1e30f;
                for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx) {
                    const float v = rgb[3 * (size_t(y) * w + xx) + c];
                    a = std::min(a, v), b = std::max(b, v);
                }
                tlo[3 * (size_t(y) * w + x) + c] = a, thi[3 * (size_t(y) * w + x) + c] = b;
            }
    lo.resize(3 * n), hi.resize(3 * n);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                float a = 1e30f, b = -1e30f;
                for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy) {
                    a = std::min(a, tlo[3 * (size_t(yy) * w + x) + c]);
                    b = std::max(b, thi[3 * (size_t(yy) * w + x) + c]);
                }
                lo[3 * (size_t(y) * w + x) + c] = a, hi[3 * (size_t(y) * w + x) + c] = b;
            }
}
// One à-trous level at `step`: `next` = the edge-stopping 3x3 filter of `cur`, row by row.
void atrous_level(const Tap& t, const Planes& cur, Planes& next, int w, int h, int step) {
    static constexpr float kH[3] = {0.25f, 0.5f, 0.25f};
#pragma omp parallel
    {
        RowSums sums(w);
#pragma omp for schedule(static)
        for (int y = 0; y < h; ++y) {
            const size_t row = size_t(y) * w;
            sums.start(&cur.r[row], &cur.g[row], &cur.b[row], &cur.var[row], kH[1] * kH[1], w);
            for (int j = -1; j <= 1; ++j) {
                const int yy = y + j * step;
                if (yy < 0 || yy >= h) continue;
                for (int i = -1; i <= 1; ++i) {
                    if (i == 0 && j == 0) continue;  // the centre: in start()
                    const int ox = i * step;
                    const int x0 = std::max(0, -ox), x1 = std::min(w, w - ox);
                    const float dist = float(std::max(std::abs(i), std::abs(j)) * step);
                    tap_row(t, sums, row, ptrdiff_t(j) * step * w + ox, x0, x1, kH[i + 1] * kH[j + 1], dist);
                }
            }
            for (int x = 0; x < w; ++x) {
                const size_t p = row + size_t(x);
                // sums.w > 0: the pixel itself always has weight kH[1]^2.
                const float inv = 1.0f / sums.w[size_t(x)];
                next.r[p] = sums.r[size_t(x)] * inv;
                next.g[p] = sums.g[size_t(x)] * inv;
                next.b[p] = sums.b[size_t(x)] * inv;
                next.lum[p] = 0.2126f * next.r[p] + 0.7152f * next.g[p] + 0.0722f * next.b[p];
                next.var[p] = sums.v[size_t(x)] * inv * inv;
            }
        }
    }
}

}  // namespace

struct Denoiser::Workspace {
    std::vector<float> input, factor, inv_sd, tmp, pre, tlo, thi, lo, hi;
    Planes cur, next;
    Guides guides;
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
    return Denoiser().run(snap, snap.guide_images(), s);
}

std::vector<float> denoise(const FilmSnapshot& snap, const AovImages& aovs, const DenoiseSettings& s) {
    return Denoiser().run(snap, aovs, s);
}

std::vector<float> Denoiser::run(const FilmSnapshot& snap, const DenoiseSettings& s) {
    return run(snap, snap.guide_images(), s);
}

std::vector<float> Denoiser::run(const FilmSnapshot& snap, const AovImages& aovs, const DenoiseSettings& s) {
    std::vector<float> out;
    run(snap, aovs, s, out);
    return out;
}

void Denoiser::run(const FilmSnapshot& snap, const AovImages& aovs, const DenoiseSettings& s, std::vector<float>& out) {
    const int w = snap.width, h = snap.height;
    const size_t n = size_t(w) * size_t(h);
    if (n == 0 || snap.rgb.size() < 3 * n) {
        out = snap.rgb;
        return;
    }
    Workspace& ws = *ws_;
    std::vector<float>& input = ws.input;
    input.resize(3 * n);
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < 3 * n; ++i) input[i] = std::isfinite(snap.rgb[i]) ? snap.rgb[i] : 0.0f;
    if (s.median > 0.0f) input = median_3x3(input, w, h, std::min(1.0f, s.median));
    Guides& g = ws.guides;
    make_guides(aovs, w, h, std::max(1e-3f, s.sigma_depth), g);

    // Demodulate: divide by the (floored) albedo, filter, multiply back.
    std::vector<float>& factor = ws.factor;
    factor.resize(3 * n);
    const bool demodulate = s.demodulate && aovs.width == w && aovs.height == h && aovs.albedo.size() >= 3 * n;
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < 3 * n; ++i)
        factor[i] = demodulate && std::isfinite(aovs.albedo[i]) ? std::max(aovs.albedo[i], kAlbedoFloor) : 1.0f;
    Planes& cur = ws.cur;
    Planes& next = ws.next;
    cur.resize(n), next.resize(n);
    const float var_scale = snap.sampler == SamplerKind::Sobol ? kSobolVarianceScale : 1.0f;
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) {
        cur.r[i] = input[3 * i] / factor[3 * i];
        cur.g[i] = input[3 * i + 1] / factor[3 * i + 1];
        cur.b[i] = input[3 * i + 2] / factor[3 * i + 2];
        cur.lum[i] = 0.2126f * cur.r[i] + 0.7152f * cur.g[i] + 0.0722f * cur.b[i];
        const float fl = std::max(1e-3f, luminance(&factor[3 * i]));
        const float v = i < snap.variance.size() ? snap.variance[i] * var_scale : 0.0f;
        cur.var[i] = std::isfinite(v) ? std::max(0.0f, v) / (fl * fl) : 0.0f;
    }
    // Pixels with fewer than 2 samples have no variance estimate: use the luminance variance
    // of their 3x3 neighbourhood instead (as SVGF does for short histories).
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
                    const double l = cur.lum[size_t(yy) * w + xx];
                    sum += l, sum2 += l * l, ++cnt;
                }
            const double m = sum / cnt;
            cur.var[p] = static_cast<float>(std::max(0.0, sum2 / cnt - m * m));
        }

    // À-trous levels with the 3x3 B-spline kernel [1 2 1]/4 (per axis) at steps 1, 2, 4, ...
    const float sig_c = std::max(1e-3f, s.sigma_color);
    std::vector<float>&inv_sd = ws.inv_sd, &tmp = ws.tmp, &pre = ws.pre;
    inv_sd.resize(n), tmp.resize(n), pre.resize(n);
    const int levels = std::clamp(s.iterations, 0, 12);
    for (int it = 0; it < levels; ++it) {
        const int step = 1 << it;
        // The noise level of each pixel: its variance prefiltered over 3x3 (as in SVGF), so a
        // pixel whose few samples happened to agree still has one. The weight uses the smaller
        // noise level of the pair (the larger inverse): a noisy pixel next to a clean bright one
        // (an emitter's edge, a firefly) does not take its light.
        blur3(cur.var, tmp, pre, w, h);
#pragma omp parallel for schedule(static)
        for (size_t i = 0; i < n; ++i) inv_sd[i] = 1.0f / (sig_c * std::sqrt(pre[i]) + 1e-4f);
        const Tap t{cur.r.data(), cur.g.data(), cur.b.data(), cur.lum.data(), cur.var.data(), inv_sd.data(),
                    g.nx.data(), g.ny.data(), g.nz.data(), g.mask.data(), g.depth.data(), g.z_grad.data(),
                    g.z_eps.data(), s.sigma_normal};
        atrous_level(t, cur, next, w, h, step);
        std::swap(cur, next);
    }

    std::vector<float>&lo = ws.lo, &hi = ws.hi;
    local_range(input, w, h, 2, ws.tlo, ws.thi, lo, hi);
    out.resize(3 * n);
    const float k = std::clamp(s.strength, 0.0f, 1.0f);
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) {
        const float f[3] = {cur.r[i], cur.g[i], cur.b[i]};
        for (int c = 0; c < 3; ++c) {
            const size_t j = 3 * i + c;
            const float filtered = std::clamp(f[c] * factor[j], lo[j], hi[j]);
            out[j] = input[j] + k * (filtered - input[j]);
        }
    }
}

}  // namespace ptcr
