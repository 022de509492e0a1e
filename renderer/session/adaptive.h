#pragma once
// Adaptive sampling: after a few uniform passes, each pass spends its samples where the
// per-pixel relative variance is high. Every pixel still gets a share of each pass (it is never
// starved) and its value stays its own sample mean. Samples go where they lower the relative
// MSE most: for per-sample relative variance s_i, n_i ∝ sqrt(s_i) minimises sum s_i / n_i.
#include <cstdint>
#include <vector>

#include "renderer/session/film.h"

namespace ptcr {

struct AdaptiveSettings {
    bool enabled = false;
    uint32_t uniform_spp = 8;     ///< samples every pixel gets uniformly before adapting
    float min_fraction = 0.25f;   ///< each adaptive pass gives every pixel >= this share of a uniform pass
};

/// Samples for each pixel in a pass of `pass_spp` samples per pixel on average, from the state
/// after the previous passes: every pixel gets floor(min_fraction * pass_spp) or more, the rest
/// goes by sqrt of the (3x3-smoothed) per-sample relative variance. Deterministic; the total is
/// pass_spp * pixels up to rounding.
std::vector<uint32_t> adaptive_allocation(const FilmSnapshot& snap, uint64_t pass_spp,
                                          const AdaptiveSettings& settings, uint64_t pass_index);

}  // namespace ptcr
