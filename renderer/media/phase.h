#pragma once
// The Henyey-Greenstein phase function of participating media. Directions are propagation
// directions: `cos_theta` is the cosine between the incoming ray's direction of travel and the
// scattered direction, so g > 0 scatters forwards (the peak is at cos_theta = 1). Sampling is
// exact (inversion of the CDF), so the sampling pdf equals the phase function's value.
#include "engine/math.h"

namespace ptcr {

/// Largest |g| the renderer uses (scene files reject |g| >= 1; baking clamps to this).
inline constexpr float kMaxPhaseG = 0.999f;

/// HG value (per steradian) for asymmetry g at cos_theta; integrates to 1 over the sphere.
float hg_phase(float g, float cos_theta);

/// A direction scattered from the travel direction `dir` (unit) with density hg_phase(g, .),
/// from two uniform numbers.
Vec3 sample_hg(float g, const Vec3& dir, Vec2 u);

/// The cosine that sample_hg draws for u.x (exposed for tests).
float sample_hg_cos(float g, float u);

}  // namespace ptcr
