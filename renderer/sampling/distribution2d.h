#pragma once
// Continuous piecewise-constant distributions on [0,1) and [0,1)^2 (pbrt's
// PiecewiseConstant1D/2D): used to importance-sample environment maps and the baked sky.
#include <cstddef>
#include <vector>

#include "engine/math.h"

namespace ptcr {

/// A piecewise-constant density on [0, 1) with `n` equal cells of the given (non-negative)
/// heights. pdf(x) = f(x) / integral; integral = mean of the heights.
class PiecewiseConstant1D {
public:
    PiecewiseConstant1D() = default;
    explicit PiecewiseConstant1D(const float* f, size_t n);
    size_t size() const { return func_.size(); }
    /// Mean of the cell heights (the integral over [0, 1)).
    double integral() const { return integral_; }
    /// A point in [0, 1) drawn with density pdf(x); `pdf` and the cell are returned.
    float sample(float u, float* pdf, size_t* cell) const;
    float pdf(float x) const;
    float cell_value(size_t i) const { return func_[i]; }

private:
    std::vector<float> func_;
    std::vector<double> cdf_;  ///< size() + 1 entries
    double integral_ = 0.0;
};

/// A piecewise-constant density on [0, 1)^2 from a width x height grid of heights (row-major,
/// row 0 at v in [0, 1/height)): v is drawn from the marginal, u from that row's conditional.
class Distribution2D {
public:
    Distribution2D() = default;
    Distribution2D(const std::vector<float>& f, int width, int height);
    bool empty() const { return !(marginal_.integral() > 0.0); }
    /// (u, v) in [0, 1)^2 with density pdf(u, v).
    Vec2 sample(Vec2 u, float* pdf) const;
    float pdf(Vec2 uv) const;
    double integral() const { return marginal_.integral(); }

private:
    int width_ = 0, height_ = 0;
    // Rows stored flat (one allocation): heights, normalized CDFs (width + 1 per row) and
    // row integrals.
    std::vector<float> func_;
    std::vector<double> cdf_;
    std::vector<double> row_integral_;
    PiecewiseConstant1D marginal_;
};

}  // namespace ptcr
