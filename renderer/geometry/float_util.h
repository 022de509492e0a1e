#pragma once
// Floating-point error analysis helpers (after pbrt-v4, "Managing Rounding Error").
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ptcr {

/// Half an ulp of 1: the bound on relative rounding error of one float operation.
inline constexpr float kMachineEpsilon = std::numeric_limits<float>::epsilon() * 0.5f;

/// Bound on the relative error of n chained float operations: n e / (1 - n e).
constexpr float gamma_bound(int n) {
    return (static_cast<float>(n) * kMachineEpsilon) / (1 - static_cast<float>(n) * kMachineEpsilon);
}

/// A cosine between a computed unit normal and a direction within this of 0 has no reliable
/// sign (the normal's own rounding): such grazing directions count as lying in the surface.
inline constexpr float kCosineRoundoff = gamma_bound(8);

inline float next_float_up(float v) {
    if (std::isinf(v) && v > 0.f) return v;
    if (v == -0.f) v = 0.f;
    uint32_t ui = std::bit_cast<uint32_t>(v);
    if (v >= 0) ++ui;
    else --ui;
    return std::bit_cast<float>(ui);
}

inline float next_float_down(float v) {
    if (std::isinf(v) && v < 0.f) return v;
    if (v == 0.f) v = -0.f;
    uint32_t ui = std::bit_cast<uint32_t>(v);
    if (v > 0) --ui;
    else ++ui;
    return std::bit_cast<float>(ui);
}

}  // namespace ptcr
