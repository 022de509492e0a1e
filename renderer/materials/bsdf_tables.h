#pragma once
// Precomputed albedo tables for energy compensation and layering:
// - GGX single-scattering directional albedo with Schlick Fresnel split into its f0 and f90
//   terms: E(mu, f0, f90) = f0 * A(mu, r) + f90 * B(mu, r), so any coloured f0/f90 works;
// - their cosine-weighted averages over mu;
// - the Charlie sheen directional albedo.
// Indexed by mu = cos(theta) and perceptual roughness r (alpha = r^2), both in [0, 1].
// BsdfTables::compute() integrates them (stratified quadrature, deterministic, ~0.3 s). The
// renderer uses the same numbers shipped as constants (bsdf_tables_data.cpp, written by the
// ptcr_gen_bsdf_tables tool; a test checks that they still match compute()), so no render
// pays for the quadrature.
#include "engine/math.h"

namespace ptcr {

inline constexpr int kBsdfTableSize = 32;

/// The raw tables: [mu][r] entries, entry i at value i / (kSize - 1).
struct BsdfTableData {
    float a[kBsdfTableSize][kBsdfTableSize];
    float b[kBsdfTableSize][kBsdfTableSize];
    float sheen[kBsdfTableSize][kBsdfTableSize];
    float avg_a[kBsdfTableSize];
    float avg_b[kBsdfTableSize];
};

/// The tables as shipped (generated from BsdfTables::compute()).
extern const BsdfTableData kShippedBsdfTables;

class BsdfTables {
public:
    static constexpr int kSize = kBsdfTableSize;

    /// A(mu, r), B(mu, r) with A + B = the F = 1 albedo.
    float ggx_a(float mu, float r) const { return lookup(d_.a, mu, r); }
    float ggx_b(float mu, float r) const { return lookup(d_.b, mu, r); }
    float ggx_avg_a(float r) const { return lookup1(d_.avg_a, r); }
    float ggx_avg_b(float r) const { return lookup1(d_.avg_b, r); }
    /// Directional albedo of GGX reflection with Schlick Fresnel (f0, f90).
    Vec3 ggx_albedo(float mu, float r, const Vec3& f0, const Vec3& f90) const {
        return f0 * ggx_a(mu, r) + f90 * ggx_b(mu, r);
    }
    Vec3 ggx_avg_albedo(float r, const Vec3& f0, const Vec3& f90) const {
        return f0 * ggx_avg_a(r) + f90 * ggx_avg_b(r);
    }
    /// Directional albedo of the Charlie sheen lobe with colour 1.
    float sheen_albedo(float mu, float r) const { return lookup(d_.sheen, mu, r); }

    constexpr explicit BsdfTables(const BsdfTableData& d) : d_(d) {}
    const BsdfTableData& data() const { return d_; }
    /// Integrates the tables from the lobes (what kShippedBsdfTables was generated from).
    static BsdfTableData compute();

private:
    static float lookup(const float (&t)[kSize][kSize], float mu, float r);
    static float lookup1(const float (&t)[kSize], float r);
    BsdfTableData d_;
};

/// The process-wide immutable tables (the shipped constants).
const BsdfTables& bsdf_tables();

}  // namespace ptcr
