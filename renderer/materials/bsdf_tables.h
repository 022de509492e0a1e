#pragma once
// Precomputed albedo tables for energy compensation and layering:
// - GGX single-scattering directional albedo with Schlick Fresnel split into its f0 and f90
//   terms: E(mu, f0, f90) = f0 * A(mu, r) + f90 * B(mu, r), so any coloured f0/f90 works;
// - their cosine-weighted averages over mu;
// - the Charlie sheen directional albedo.
// Indexed by mu = cos(theta) and perceptual roughness r (alpha = r^2), both in [0, 1]. Built
// once, deterministically (stratified quadrature), on first use; immutable afterwards.
#include "engine/math.h"

namespace ptcr {

class BsdfTables {
public:
    static constexpr int kSize = 32;

    /// A(mu, r), B(mu, r) with A + B = the F = 1 albedo.
    float ggx_a(float mu, float r) const { return lookup(a_, mu, r); }
    float ggx_b(float mu, float r) const { return lookup(b_, mu, r); }
    float ggx_avg_a(float r) const { return lookup1(avg_a_, r); }
    float ggx_avg_b(float r) const { return lookup1(avg_b_, r); }
    /// Directional albedo of GGX reflection with Schlick Fresnel (f0, f90).
    Vec3 ggx_albedo(float mu, float r, const Vec3& f0, const Vec3& f90) const {
        return f0 * ggx_a(mu, r) + f90 * ggx_b(mu, r);
    }
    Vec3 ggx_avg_albedo(float r, const Vec3& f0, const Vec3& f90) const {
        return f0 * ggx_avg_a(r) + f90 * ggx_avg_b(r);
    }
    /// Directional albedo of the Charlie sheen lobe with colour 1.
    float sheen_albedo(float mu, float r) const { return lookup(sheen_, mu, r); }

    BsdfTables();

private:
    static float lookup(const float (&t)[kSize][kSize], float mu, float r);
    static float lookup1(const float (&t)[kSize], float r);
    float a_[kSize][kSize], b_[kSize][kSize], sheen_[kSize][kSize];
    float avg_a_[kSize], avg_b_[kSize];
};

/// The process-wide immutable tables (built on first call, thread-safe).
const BsdfTables& bsdf_tables();

}  // namespace ptcr
