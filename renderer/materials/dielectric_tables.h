#pragma once
// Energy compensation for rough dielectric interfaces (glass, water): the single-scattering
// GGX BSDF loses the light that bounces more than once between microfacets, up to half of it
// at roughness 1, and a glass object compounds that loss at every crossing (a rough glass
// sphere in a white furnace came out at 0.14). DielectricLobe adds a multiple-scattering lobe
// (after Kulla and Conty 2017, "Revisiting Physically Based Shading at Imageworks"): diffuse in
// shape, reciprocal, and exactly as strong as the tabulated loss on each side, split between
// reflection and transmission like the single-scattering light (docs/materials.md).
//
// Tables: the energy albedo (reflection + transmission, without radiance scaling) of the
// single-scattering lobe, E_out(mu, r, eta) seen from outside and E_in from inside, for
// mu = cos(theta) and perceptual roughness r in [0, 1] and eta = interior / exterior IOR in
// [1, 3], indexed by x = (eta - 1) / (eta + 1) in [0, 0.5]; their cosine-weighted averages;
// the transmitted part of the outside average. DielectricTables::compute() integrates them
// (stratified, deterministic); renders use the same numbers shipped as constants
// (dielectric_tables_data.cpp, written by ptcr_gen_bsdf_tables; a test checks they match).
#include "engine/math.h"

namespace ptcr {

inline constexpr int kDielectricTableSize = 16;

struct DielectricTableData {
    static constexpr int N = kDielectricTableSize;
    float e_out[N][N][N];  ///< [eta][r][mu]
    float e_in[N][N][N];
    float avg_e_out[N][N];  ///< [eta][r]
    float avg_e_in[N][N];
    float avg_t_out[N][N];
};

extern const DielectricTableData kShippedDielectricTables;

/// The multiple-scattering lobe of one rough interface (see DielectricLobe). In radiance form,
/// with g_out(mu) = 1 - E_out(mu), g_in(mu) = 1 - E_in(mu):
///   reflection outside  f = refl_out * g_out(mu_o) g_out(mu_i)
///   reflection inside   f = refl_in  * g_in(mu_o)  g_in(mu_i)
///   wo outside, wi in   f = trans_oi * g_out(mu_o) g_in(mu_i)
///   wo inside, wi out   f = trans_io * g_in(mu_o)  g_out(mu_i)   (= eta^2 trans_oi)
/// `p_refl_out`, `p_refl_in`: the energy share of the lobe that reflects, from each side.
struct DielectricMs {
    bool on = false;
    float r = 0.0f, eta = 1.0f;
    float refl_out = 0.0f, refl_in = 0.0f, trans_oi = 0.0f, trans_io = 0.0f;
    float p_refl_out = 1.0f, p_refl_in = 1.0f;
};

class DielectricTables {
public:
    static constexpr int kSize = kDielectricTableSize;
    constexpr explicit DielectricTables(const DielectricTableData& d) : d_(d) {}

    /// Energy albedo of the single-scattering lobe from wo with cosine `mu` on the `inside`
    /// (eta: interior over exterior IOR; below 1 the sides swap).
    float albedo(bool inside, float mu, float r, float eta) const;
    /// The multiple-scattering lobe for roughness r (perceptual) and eta.
    DielectricMs ms_lobe(float r, float eta) const;

    const DielectricTableData& data() const { return d_; }
    static DielectricTableData compute();

private:
    const DielectricTableData& d_;
};

const DielectricTables& dielectric_tables();

}  // namespace ptcr
