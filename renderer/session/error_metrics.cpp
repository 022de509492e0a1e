#include "renderer/session/error_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ptcr {

namespace {
double finite_or_zero(float v) { return std::isfinite(v) ? double(v) : 0.0; }

std::vector<double> luminance01(const std::vector<float>& rgb, size_t n) {
    std::vector<double> l(n);
    for (size_t i = 0; i < n; ++i) {
        double y = 0.2126 * finite_or_zero(rgb[3 * i]) + 0.7152 * finite_or_zero(rgb[3 * i + 1]) +
                   0.0722 * finite_or_zero(rgb[3 * i + 2]);
        l[i] = std::clamp(y, 0.0, 1.0);
    }
    return l;
}

// Separable Gaussian blur (radius 5, sigma 1.5) with clamped borders.
std::vector<double> blur(const std::vector<double>& v, int w, int h) {
    constexpr int r = 5;
    double k[2 * r + 1], ks = 0;
    for (int i = -r; i <= r; ++i) ks += k[i + r] = std::exp(-0.5 * i * i / (1.5 * 1.5));
    for (double& x : k) x /= ks;
    std::vector<double> tmp(v.size()), out(v.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            for (int i = -r; i <= r; ++i) s += k[i + r] * v[size_t(y) * w + std::clamp(x + i, 0, w - 1)];
            tmp[size_t(y) * w + x] = s;
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            for (int i = -r; i <= r; ++i) s += k[i + r] * tmp[size_t(std::clamp(y + i, 0, h - 1)) * w + x];
            out[size_t(y) * w + x] = s;
        }
    return out;
}
}  // namespace

double ssim_luminance(const std::vector<float>& a, const std::vector<float>& b, int width, int height) {
    const size_t n = size_t(width) * size_t(height);
    if (n == 0) return 1.0;
    std::vector<double> x = luminance01(a, n), y = luminance01(b, n);
    std::vector<double> xx(n), yy(n), xy(n);
    for (size_t i = 0; i < n; ++i) {
        xx[i] = x[i] * x[i];
        yy[i] = y[i] * y[i];
        xy[i] = x[i] * y[i];
    }
    auto mx = blur(x, width, height), my = blur(y, width, height);
    auto sxx = blur(xx, width, height), syy = blur(yy, width, height), sxy = blur(xy, width, height);
    constexpr double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
        double vx = sxx[i] - mx[i] * mx[i], vy = syy[i] - my[i] * my[i], cxy = sxy[i] - mx[i] * my[i];
        sum += ((2 * mx[i] * my[i] + c1) * (2 * cxy + c2)) /
               ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
    }
    return sum / double(n);
}

ErrorMetrics compare_images(const std::vector<float>& image, const std::vector<float>& reference,
                            int width, int height) {
    ErrorMetrics m;
    const size_t n = size_t(width) * size_t(height);
    if (n == 0 || image.size() < 3 * n || reference.size() < 3 * n) return m;
    double se = 0, rel = 0, rae = 0;
    for (size_t i = 0; i < 3 * n; ++i) {
        double x = finite_or_zero(image[i]), r = finite_or_zero(reference[i]);
        double d = x - r;
        se += d * d;
        rel += d * d / (r * r + kRelMseEpsilon);
        rae += std::fabs(d) / (std::fabs(r) + kRelMseEpsilon);
    }
    const double cnt = double(3 * n);
    m.rmse = std::sqrt(se / cnt);
    m.relmse = rel / cnt;
    m.mrae = rae / cnt;
    m.ssim = ssim_luminance(image, reference, width, height);
    return m;
}

NoiseEstimate estimate_noise(const FilmSnapshot& snap) {
    NoiseEstimate e;
    e.spp = snap.min_spp;
    const size_t n = snap.variance.size();
    if (n == 0 || snap.rgb.size() < 3 * n) return e;
    double sum_lum = 0, sum_var = 0, rel = 0;
    for (size_t i = 0; i < n; ++i) {
        double lum = 0.2126 * double(snap.rgb[3 * i]) + 0.7152 * double(snap.rgb[3 * i + 1]) +
                     0.0722 * double(snap.rgb[3 * i + 2]);
        double var = double(snap.variance[i]);
        sum_lum += lum;
        sum_var += var;
        rel += var / (lum * lum + kRelMseEpsilon);
    }
    const double mean = sum_lum / double(n);
    e.rel_std_error_mean = mean > 0 ? std::sqrt(sum_var) / double(n) / mean : 0.0;
    e.relmse = rel / double(n);
    e.rel_noise = std::sqrt(e.relmse);
    return e;
}

std::vector<float> relative_error_image(const FilmSnapshot& snap) {
    const size_t n = snap.variance.size();
    std::vector<float> out(n, 0.0f);
    for (size_t i = 0; i < n && 3 * i + 2 < snap.rgb.size(); ++i) {
        float lum = 0.2126f * snap.rgb[3 * i] + 0.7152f * snap.rgb[3 * i + 1] + 0.0722f * snap.rgb[3 * i + 2];
        out[i] = std::sqrt(std::max(0.0f, snap.variance[i])) / (std::fabs(lum) + 0.1f);
    }
    return out;
}

double predicted_seconds_to_noise(double current, double target, double seconds) {
    if (!(current > 0.0) || !std::isfinite(current) || !(target > 0.0)) return std::numeric_limits<double>::infinity();
    if (current <= target) return 0.0;
    const double r = current / target;
    return seconds * (r * r - 1.0);
}

}  // namespace ptcr
