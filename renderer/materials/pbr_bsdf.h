#pragma once
// The glTF 2.0 metallic-roughness BSDF with its KHR extensions, as a mixture of lobes in the
// local shading frame:
//
//   f = sheen + s_sh(wo) s_sh(wi) [ clearcoat + s_cc(wo) s_cc(wi) base ]
//   base = metallic * (conductor GGX + multiple-scattering compensation)
//        + (1 - metallic) [ (1 - transmission) (specular GGX + diffuse) + transmission * BTDF ]
//
// - conductor: Schlick Fresnel with f0 = base colour (glTF), plus Kulla-Conty's compensation
//   lobe so rough metals keep their energy;
// - specular layer: Schlick with KHR_materials_specular's f0 and f90; the diffuse lobe under it
//   is scaled by (1 - E(wo)) (1 - E(wi)) / (1 - E_avg) with E the layer's tabulated albedo, so
//   the pair conserves energy exactly and stays reciprocal;
// - transmission: a rough or smooth dielectric interface (exact Fresnel, TIR) for volumes, or
//   a thin slab when thin-walled; tinted by the base colour (sqrt per crossing for volumes, so
//   an enter-exit pair tints once);
// - clearcoat (IOR 1.5 GGX) and sheen (Charlie) layers scale what is below them by one minus
//   their albedo at both directions (reciprocal, never above one).
// Lobes are chosen for sampling in proportion to their estimated albedo at wo.
#include <limits>
#include <optional>

#include "renderer/materials/lobes.h"

namespace ptcr {

/// Material parameters at one shading point (textures already applied).
struct PbrParams {
    Vec3 base_color{0.8f};
    float metallic = 0.0f;
    Vec3 edge_tint{1.0f};  ///< f90 of the conductor
    float roughness = 1.0f;  ///< perceptual; alpha = roughness^2
    float ior = 1.5f;
    float specular = 0.0f;   ///< KHR_materials_specular factor (f90 of the dielectric layer)
    Vec3 specular_color{1.0f};
    float transmission = 0.0f;
    bool thin_walled = true;
    float clearcoat = 0.0f;
    float clearcoat_roughness = 0.0f;
    Vec3 sheen_color{0.0f};
    float sheen_roughness = 0.0f;
};

/// kLayers = false: the base lobes only (metal, specular layer, diffuse). Materials without
/// sheen, clear coat and transmission use it, so they pay nothing for those lobes (their
/// parameters, if given, are ignored); PbrBsdf is the full model.
template <bool kLayers>
class PbrBsdfT {
public:
    explicit PbrBsdfT(const PbrParams& p);

    Vec3 eval(const Vec3& wo, const Vec3& wi) const;
    float pdf(const Vec3& wo, const Vec3& wi) const;
    std::optional<BsdfSample> sample(const Vec3& wo, Vec2 u, float uc) const;
    /// True when every lobe is a delta (smooth mirror or glass): no light sampling.
    bool is_specular() const { return all_specular_; }
    /// True when the BSDF can send light through the surface.
    bool has_transmission() const { return trans_w_ > 0.0f; }
    /// The albedo-like colour for AOVs.
    Vec3 albedo() const { return p_.base_color; }
    /// Tilts the clear coat to its own shading normal `n` (in this BSDF's shading frame, z >= 0):
    /// the coat's lobe and the attenuation it puts on the layers beneath use it. Call before use.
    void set_coat_normal(const Vec3& n);

private:
    enum Lobe { kSheen, kCoat, kMetal, kMetalMs, kSpec, kDiffuse, kTrans, kNumLobes };
    /// Lobe selection probabilities at wo, and the specular layer's albedo E(wo).
    void lobe_probs(const Vec3& wo, float probs[kNumLobes], Vec3& e_spec) const;
    /// What depends on wo alone, computed once per wo: a path vertex asks for the same wo in
    /// sample(), eval() and pdf() (BSDF and light samples), so its table lookups run once.
    struct WoTerms {
        Vec3 wo{std::numeric_limits<float>::quiet_NaN()};
        float pr[kNumLobes] = {};
        Vec3 e_spec{0.0f};
    };
    const WoTerms& at(const Vec3& wo) const;
    float sheen_scale(float mu) const;
    float coat_scale(float mu) const;  ///< mu: the cosine in the coat's frame
    /// |cos| of w against the coat's normal.
    float coat_mu(const Vec3& w) const { return std::fabs(coat_tilted_ ? glm::dot(w, coat_frame_.z) : w.z); }
    Vec3 to_coat(const Vec3& w) const { return coat_tilted_ ? coat_frame_.to_local(w) : w; }
    float layer_scale(const Vec3& w) const { return sheen_scale(std::fabs(w.z)) * coat_scale(coat_mu(w)); }
    Vec3 diffuse_scale(const Vec3& eo, float mu_i) const;  ///< eo: E(wo) of the specular layer
    Vec3 metal_ms(float mu_o, float mu_i) const;

    PbrParams p_;
    GgxReflectionLobe metal_, spec_, coat_;
    DielectricLobe glass_;
    ThinDielectricLobe thin_;
    SheenLobe sheen_;
    Vec3 spec_f0_, spec_f90_, spec_avg_, metal_fms_;
    float e1_avg_ = 1.0f;
    float metal_w_, dielectric_w_, trans_w_;
    bool all_specular_ = false;
    bool coat_tilted_ = false;
    Frame coat_frame_{};
    mutable WoTerms wo_;  ///< a cache: a PbrBsdfT is used by one thread (per path vertex)
};

using PbrBsdf = PbrBsdfT<true>;
using PbrBaseBsdf = PbrBsdfT<false>;
/// True when `p` has no sheen, clear coat or transmission: PbrBaseBsdf(p) is then PbrBsdf(p).
inline bool base_lobes_only(const PbrParams& p) {
    return p.sheen_color == Vec3(0.0f) && !(p.clearcoat > 0.0f) && !(p.transmission > 0.0f);
}

extern template class PbrBsdfT<true>;
extern template class PbrBsdfT<false>;

}  // namespace ptcr
