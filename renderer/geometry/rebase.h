#pragma once
// Where to put the origin of a set of positions so that floats keep their precision
// (docs/robustness.md, renderer/scene/render_origin.h).
#include <algorithm>
#include <cmath>

#include "engine/math.h"

namespace ptcr {

/// Positions whose centre is within this many half-extents of the origin stay where they are.
inline constexpr double kRebaseRatio = 4.0;

/// (0, 0, 0) if the box [lo, hi] is near the origin (its centre within kRebaseRatio of its
/// half-extents); otherwise its centre, rounded to a multiple of a power of two near the
/// half-extent, so that float positions moved by it stay exact.
inline Vec3d rebase_point(const Vec3d& lo, const Vec3d& hi) {
    const Vec3d c = 0.5 * (lo + hi);
    const Vec3d e = hi - lo;
    const double half = std::max(0.5 * std::max({e.x, e.y, e.z}), 1e-300);
    if (std::max({std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)}) <= kRebaseRatio * half) return Vec3d(0.0);
    const double q = std::exp2(std::floor(std::log2(half)));
    return Vec3d(std::round(c.x / q) * q, std::round(c.y / q) * q, std::round(c.z / q) * q);
}

}  // namespace ptcr
