#include "renderer/sampling/distribution2d.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

namespace {

// Fills cdf[0..n] for heights f[0..n) (already clean); returns the integral (mean height).
double build_cdf(const float* f, size_t n, double* cdf) {
    cdf[0] = 0.0;
    for (size_t i = 0; i < n; ++i) cdf[i + 1] = cdf[i] + double(f[i]) / double(n);
    const double integral = cdf[n];
    if (integral > 0.0)
        for (size_t i = 1; i <= n; ++i) cdf[i] /= integral;
    else  // all zero: uniform, so sampling stays defined (pdf reports 0 through integral)
        for (size_t i = 1; i <= n; ++i) cdf[i] = double(i) / double(n);
    cdf[n] = 1.0;
    return integral;
}

// A point in [0, 1) from cells [cdf[i], cdf[i+1]) of heights f; its pdf and cell.
float sample_cdf(const float* f, const double* cdf, size_t n, double integral, float u, float* pdf, size_t* cell) {
    // Last i with cdf[i] <= u (zero-width cells are skipped by the search).
    const double* it = std::upper_bound(cdf, cdf + n + 1, double(u));
    size_t i = static_cast<size_t>(std::max<std::ptrdiff_t>(0, (it - cdf) - 1));
    i = std::min(i, n - 1);
    while (i > 0 && f[i] == 0.0f && integral > 0.0) --i;  // rounding at the ends only
    const double width = cdf[i + 1] - cdf[i];
    const double du = std::clamp(width > 0.0 ? (double(u) - cdf[i]) / width : 0.5, 0.0, 1.0);
    if (cell) *cell = i;
    if (pdf) *pdf = integral > 0.0 ? static_cast<float>(double(f[i]) / integral) : 0.0f;
    return std::min(static_cast<float>((double(i) + du) / double(n)), 0x1.fffffep-1f);
}

float clean(float v) { return (v > 0.0f && std::isfinite(v)) ? v : 0.0f; }

}  // namespace

PiecewiseConstant1D::PiecewiseConstant1D(const float* f, size_t n) : func_(f, f + n), cdf_(n + 1) {
    for (float& v : func_) v = clean(v);
    integral_ = n ? build_cdf(func_.data(), n, cdf_.data()) : 0.0;
}

float PiecewiseConstant1D::sample(float u, float* pdf, size_t* cell) const {
    return sample_cdf(func_.data(), cdf_.data(), func_.size(), integral_, u, pdf, cell);
}

float PiecewiseConstant1D::pdf(float x) const {
    if (!(integral_ > 0.0) || func_.empty()) return 0.0f;
    auto i = static_cast<size_t>(std::clamp(double(x) * double(func_.size()), 0.0, double(func_.size() - 1)));
    return static_cast<float>(double(func_[i]) / integral_);
}

Distribution2D::Distribution2D(const std::vector<float>& f, int width, int height)
    : width_(width), height_(height) {
    if (width <= 0 || height <= 0 || f.size() != size_t(width) * size_t(height)) {
        width_ = height_ = 0;
        return;
    }
    const auto W = size_t(width), H = size_t(height);
    func_.resize(W * H);
    for (size_t i = 0; i < W * H; ++i) func_[i] = clean(f[i]);
    cdf_.resize(H * (W + 1));
    row_integral_.resize(H);
    std::vector<float> marg(H);
    for (size_t y = 0; y < H; ++y) {
        row_integral_[y] = build_cdf(func_.data() + y * W, W, cdf_.data() + y * (W + 1));
        marg[y] = static_cast<float>(row_integral_[y]);
    }
    marginal_ = PiecewiseConstant1D(marg.data(), marg.size());
}

Vec2 Distribution2D::sample(Vec2 u, float* pdf) const {
    float pv = 0.0f, pu = 0.0f;
    size_t row = 0;
    const auto W = size_t(width_);
    float v = marginal_.sample(u.y, &pv, &row);
    float x = sample_cdf(func_.data() + row * W, cdf_.data() + row * (W + 1), W, row_integral_[row], u.x, &pu, nullptr);
    if (pdf) *pdf = pv * pu;
    return {x, v};
}

float Distribution2D::pdf(Vec2 uv) const {
    if (empty()) return 0.0f;
    auto y = static_cast<size_t>(std::clamp(double(uv.y) * height_, 0.0, double(height_ - 1)));
    auto x = static_cast<size_t>(std::clamp(double(uv.x) * width_, 0.0, double(width_ - 1)));
    return static_cast<float>(double(func_[y * size_t(width_) + x]) / marginal_.integral());
}

}  // namespace ptcr
