#include "renderer/distribution2d.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

PiecewiseConstant1D::PiecewiseConstant1D(const float* f, size_t n) : func_(f, f + n), cdf_(n + 1) {
    for (float& v : func_) v = (v > 0.0f && std::isfinite(v)) ? v : 0.0f;
    cdf_[0] = 0.0;
    for (size_t i = 0; i < n; ++i) cdf_[i + 1] = cdf_[i] + double(func_[i]) / double(n);
    integral_ = cdf_[n];
    if (integral_ > 0.0)
        for (size_t i = 1; i <= n; ++i) cdf_[i] /= integral_;
    else  // all zero: uniform, so sampling stays defined (pdf reports 0 through integral)
        for (size_t i = 1; i <= n; ++i) cdf_[i] = double(i) / double(n);
    cdf_[n] = 1.0;
}

float PiecewiseConstant1D::sample(float u, float* pdf, size_t* cell) const {
    const size_t n = func_.size();
    // Last cell i with cdf_[i] <= u, skipping zero-width cells.
    auto it = std::upper_bound(cdf_.begin(), cdf_.end(), double(u));
    size_t i = static_cast<size_t>(std::max<std::ptrdiff_t>(0, (it - cdf_.begin()) - 1));
    i = std::min(i, n - 1);
    while (i + 1 < n && cdf_[i + 1] <= double(u)) ++i;
    while (i > 0 && func_[i] == 0.0f && integral_ > 0.0) --i;  // rounding at the ends only
    double width = cdf_[i + 1] - cdf_[i];
    double du = width > 0.0 ? (double(u) - cdf_[i]) / width : 0.5;
    du = std::clamp(du, 0.0, 1.0);
    if (cell) *cell = i;
    if (pdf) *pdf = integral_ > 0.0 ? static_cast<float>(double(func_[i]) / integral_) : 0.0f;
    float x = static_cast<float>((double(i) + du) / double(n));
    return std::min(x, 0x1.fffffep-1f);
}

float PiecewiseConstant1D::pdf(float x) const {
    if (!(integral_ > 0.0) || func_.empty()) return 0.0f;
    auto i = static_cast<size_t>(std::clamp(double(x) * double(func_.size()), 0.0, double(func_.size() - 1)));
    return static_cast<float>(double(func_[i]) / integral_);
}

Distribution2D::Distribution2D(const std::vector<float>& f, int width, int height)
    : width_(width), height_(height) {
    if (width <= 0 || height <= 0 || f.size() != size_t(width) * size_t(height)) return;
    rows_.reserve(size_t(height));
    std::vector<float> marg(static_cast<size_t>(height));
    for (int y = 0; y < height; ++y) {
        rows_.emplace_back(f.data() + size_t(y) * size_t(width), size_t(width));
        marg[size_t(y)] = static_cast<float>(rows_.back().integral());
    }
    marginal_ = PiecewiseConstant1D(marg.data(), marg.size());
}

Vec2 Distribution2D::sample(Vec2 u, float* pdf) const {
    float pv = 0.0f, pu = 0.0f;
    size_t row = 0;
    float v = marginal_.sample(u.y, &pv, &row);
    float x = rows_[row].sample(u.x, &pu, nullptr);
    if (pdf) *pdf = pv * pu;
    return {x, v};
}

float Distribution2D::pdf(Vec2 uv) const {
    if (empty()) return 0.0f;
    auto y = static_cast<size_t>(std::clamp(double(uv.y) * height_, 0.0, double(height_ - 1)));
    auto x = static_cast<size_t>(std::clamp(double(uv.x) * width_, 0.0, double(width_ - 1)));
    return static_cast<float>(double(rows_[y].cell_value(x)) / marginal_.integral());
}

}  // namespace ptcr
