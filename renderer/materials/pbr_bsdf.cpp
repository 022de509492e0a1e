#include "renderer/materials/pbr_bsdf.h"

#include <algorithm>
#include <cmath>

#include "renderer/materials/bsdf_tables.h"

namespace ptcr {

namespace {
float lum(const Vec3& c) { return std::max(0.0f, luminance(c)); }
float max3(const Vec3& c) { return std::max(c.x, std::max(c.y, c.z)); }
// The base-only BSDF has no sheen, clear coat or transmission, whatever it is given.
PbrParams without_layers(PbrParams p, bool layers) {
    if (!layers) {
        p.sheen_color = Vec3(0.0f);
        p.clearcoat = 0.0f;
        p.transmission = 0.0f;
    }
    return p;
}
}  // namespace

template <bool kLayers>
PbrBsdfT<kLayers>::PbrBsdfT(const PbrParams& params)
    : p_(without_layers(params, kLayers)),
      metal_{GgxDistribution(p_.roughness * p_.roughness), p_.base_color, p_.edge_tint},
      spec_{GgxDistribution(p_.roughness * p_.roughness), Vec3(0.0f), Vec3(0.0f)},
      coat_{GgxDistribution(p_.clearcoat_roughness * p_.clearcoat_roughness), Vec3(0.04f), Vec3(1.0f)},
      glass_{GgxDistribution(p_.roughness * p_.roughness), p_.ior, glm::sqrt(p_.base_color)},
      thin_{GgxDistribution(p_.roughness * p_.roughness), p_.ior, p_.base_color},
      sheen_{p_.sheen_color, p_.sheen_roughness} {
    const PbrParams& p = p_;
    if (kLayers && p.transmission > 0.0f) {  // energy compensation of rough transmission
        if (p.thin_walled) thin_.set_energy_compensation(p.roughness);
        else glass_.ms = dielectric_tables().ms_lobe(p.roughness, p.ior);
    }
    const BsdfTables& t = bsdf_tables();
    const float r = p.roughness;
    spec_f0_ = glm::min(Vec3(f0_from_ior(p.ior)) * p.specular_color, Vec3(1.0f)) * p.specular;
    spec_f90_ = Vec3(p.specular);
    spec_.f0 = spec_f0_;
    spec_.f90 = spec_f90_;
    metal_w_ = p.metallic;
    dielectric_w_ = (1.0f - p.metallic) * (1.0f - p.transmission);
    trans_w_ = (1.0f - p.metallic) * p.transmission;
    // Only the lobes the material has pay for their tables (a dielectric never reads the
    // metal's compensation, a metal never the specular layer's average).
    spec_avg_ = dielectric_w_ > 0.0f ? t.ggx_avg_albedo(r, spec_f0_, spec_f90_) : Vec3(0.0f);
    if (metal_w_ > 0.0f) {
        e1_avg_ = t.ggx_avg_a(r) + t.ggx_avg_b(r);
        // Kulla-Conty: Fresnel average of Schlick (f0 + (1 - f0) / 21) and the compensation colour.
        Vec3 f_avg = p.base_color + (p.edge_tint - p.base_color) / 21.0f;
        metal_fms_ = f_avg * f_avg * e1_avg_ / (Vec3(1.0f) - f_avg * (1.0f - e1_avg_));
    } else {
        metal_fms_ = Vec3(0.0f);
    }
    const bool smooth = metal_.dist.effectively_smooth();
    all_specular_ = smooth && p.sheen_color == Vec3(0.0f) &&
                    (p.clearcoat == 0.0f || coat_.dist.effectively_smooth()) &&
                    (dielectric_w_ == 0.0f || (max3(p.base_color) == 0.0f && spec_f0_ == Vec3(0.0f) && p.specular == 0.0f));
    // A dielectric base always has its diffuse lobe unless the base colour is black.
    if (dielectric_w_ > 0.0f && max3(p.base_color) > 0.0f) all_specular_ = false;
}

template <bool kLayers>
void PbrBsdfT<kLayers>::set_coat_normal(const Vec3& n) {
    if (!kLayers || !(p_.clearcoat > 0.0f)) return;
    const float len = glm::length(n);
    if (!(len > 0.0f) || !std::isfinite(len)) return;
    const Vec3 z = n / len;
    if (z.z >= 1.0f - 1e-7f) return;  // the shading normal itself
    coat_frame_ = Frame::from_z(z);
    coat_tilted_ = true;
    wo_ = WoTerms{};
}

template <bool kLayers>
float PbrBsdfT<kLayers>::sheen_scale(float mu) const {
    if constexpr (!kLayers) return 1.0f;
    if (p_.sheen_color == Vec3(0.0f)) return 1.0f;
    return std::max(0.0f, 1.0f - max3(p_.sheen_color) * bsdf_tables().sheen_albedo(mu, p_.sheen_roughness));
}

template <bool kLayers>
float PbrBsdfT<kLayers>::coat_scale(float mu) const {
    if constexpr (!kLayers) return 1.0f;
    if (!(p_.clearcoat > 0.0f)) return 1.0f;
    const BsdfTables& t = bsdf_tables();
    return std::max(0.0f, 1.0f - p_.clearcoat * lum(t.ggx_albedo(mu, p_.clearcoat_roughness, Vec3(0.04f), Vec3(1.0f))));
}

template <bool kLayers>
Vec3 PbrBsdfT<kLayers>::diffuse_scale(const Vec3& eo, float mu_i) const {
    const BsdfTables& t = bsdf_tables();
    Vec3 ei = t.ggx_albedo(mu_i, p_.roughness, spec_f0_, spec_f90_);
    Vec3 denom = glm::max(Vec3(1.0f) - spec_avg_, Vec3(1e-4f));
    return glm::clamp((Vec3(1.0f) - eo) * (Vec3(1.0f) - ei) / denom, Vec3(0.0f), Vec3(4.0f));
}

template <bool kLayers>
Vec3 PbrBsdfT<kLayers>::metal_ms(float mu_o, float mu_i) const {
    const BsdfTables& t = bsdf_tables();
    if (e1_avg_ >= 0.9999f) return Vec3(0.0f);
    float eo = t.ggx_a(mu_o, p_.roughness) + t.ggx_b(mu_o, p_.roughness);
    float ei = t.ggx_a(mu_i, p_.roughness) + t.ggx_b(mu_i, p_.roughness);
    float k = std::max(0.0f, 1.0f - eo) * std::max(0.0f, 1.0f - ei) / (kPi * (1.0f - e1_avg_));
    return metal_fms_ * k;
}

template <bool kLayers>
const typename PbrBsdfT<kLayers>::WoTerms& PbrBsdfT<kLayers>::at(const Vec3& wo) const {
    if (!(wo_.wo == wo)) {
        lobe_probs(wo, wo_.pr, wo_.e_spec);
        wo_.wo = wo;
    }
    return wo_;
}

template <bool kLayers>
void PbrBsdfT<kLayers>::lobe_probs(const Vec3& wo, float pr[kNumLobes], Vec3& e_spec) const {
    const BsdfTables& t = bsdf_tables();
    const float mu = std::fabs(wo.z);
    const float r = p_.roughness;
    float s_sh = 1.0f, e_sh = 0.0f;
    if (kLayers && p_.sheen_color != Vec3(0.0f)) {
        e_sh = lum(p_.sheen_color) * t.sheen_albedo(mu, p_.sheen_roughness);
        s_sh = 1.0f - max3(p_.sheen_color) * t.sheen_albedo(mu, p_.sheen_roughness);
    }
    float e_cc = 0.0f, s_cc = 1.0f;
    if (kLayers && p_.clearcoat > 0.0f) {
        e_cc = p_.clearcoat * lum(t.ggx_albedo(coat_mu(wo), p_.clearcoat_roughness, Vec3(0.04f), Vec3(1.0f)));
        s_cc = 1.0f - e_cc;
    }
    const float sb = std::max(0.0f, s_sh) * std::max(0.0f, s_cc);
    pr[kSheen] = e_sh;
    pr[kCoat] = std::max(0.0f, s_sh) * e_cc;
    pr[kMetal] = pr[kMetalMs] = pr[kSpec] = pr[kDiffuse] = 0.0f;
    if (metal_w_ > 0.0f) {
        pr[kMetal] = sb * metal_w_ * lum(t.ggx_albedo(mu, r, p_.base_color, p_.edge_tint));
        if (!metal_.dist.effectively_smooth())
            pr[kMetalMs] = sb * metal_w_ * lum(metal_fms_) * std::max(0.0f, 1.0f - (t.ggx_a(mu, r) + t.ggx_b(mu, r)));
    }
    e_spec = Vec3(0.0f);
    if (dielectric_w_ > 0.0f) {
        const Vec3 es = t.ggx_albedo(mu, r, spec_f0_, spec_f90_);
        e_spec = es;
        pr[kSpec] = sb * dielectric_w_ * lum(es);
        pr[kDiffuse] = sb * dielectric_w_ * lum(p_.base_color * (Vec3(1.0f) - es));
    }
    pr[kTrans] = kLayers ? sb * trans_w_ : 0.0f;
    float total = 0.0f;
    for (int i = 0; i < kNumLobes; ++i) total += pr[i];
    if (!(total > 0.0f)) {
        for (int i = 0; i < kNumLobes; ++i) pr[i] = 0.0f;
        return;
    }
    for (int i = 0; i < kNumLobes; ++i) pr[i] /= total;
}

template <bool kLayers>
Vec3 PbrBsdfT<kLayers>::eval(const Vec3& wo, const Vec3& wi) const {
    const float mo = std::fabs(wo.z), mi = std::fabs(wi.z);
    const bool refl = wo.z * wi.z > 0;
    Vec3 base(0.0f);
    if (refl) {
        if (metal_w_ > 0) base += metal_w_ * (metal_.eval(wo, wi) + metal_ms(mo, mi));
        if (dielectric_w_ > 0)
            base += dielectric_w_ * (spec_.eval(wo, wi) + p_.base_color * kInvPi * diffuse_scale(at(wo).e_spec, mi));
    }
    if (kLayers && trans_w_ > 0) base += trans_w_ * (p_.thin_walled ? thin_.eval(wo, wi) : glass_.eval(wo, wi));
    Vec3 f = base;
    if (kLayers && (p_.clearcoat > 0.0f || p_.sheen_color != Vec3(0.0f))) {
        f *= layer_scale(wo) * layer_scale(wi);
        if (refl && p_.clearcoat > 0.0f)
            f += sheen_scale(mo) * sheen_scale(mi) * p_.clearcoat * coat_.eval(to_coat(wo), to_coat(wi));
        if (refl && p_.sheen_color != Vec3(0.0f)) f += sheen_.eval(wo, wi);
    }
    return f;
}

template <bool kLayers>
float PbrBsdfT<kLayers>::pdf(const Vec3& wo, const Vec3& wi) const {
    const float* pr = at(wo).pr;
    float p = 0.0f;
    if (kLayers && pr[kSheen] > 0) p += pr[kSheen] * SheenLobe::pdf(wo, wi);
    if (kLayers && pr[kCoat] > 0 && wo.z * wi.z > 0) p += pr[kCoat] * coat_.pdf(to_coat(wo), to_coat(wi));
    if (pr[kMetal] > 0) p += pr[kMetal] * metal_.pdf(wo, wi);
    if (pr[kMetalMs] > 0) p += pr[kMetalMs] * DiffuseLobe::pdf(wo, wi);
    if (pr[kSpec] > 0) p += pr[kSpec] * spec_.pdf(wo, wi);
    if (pr[kDiffuse] > 0) p += pr[kDiffuse] * DiffuseLobe::pdf(wo, wi);
    if (kLayers && pr[kTrans] > 0) p += pr[kTrans] * (p_.thin_walled ? thin_.pdf(wo, wi) : glass_.pdf(wo, wi));
    return p;
}

template <bool kLayers>
std::optional<BsdfSample> PbrBsdfT<kLayers>::sample(const Vec3& wo, Vec2 u, float uc) const {
    if (wo.z == 0.0f) return std::nullopt;
    const float* pr = at(wo).pr;
    // Choose a lobe; reuse the remainder of uc inside the chosen lobe.
    int lobe = -1;
    float acc = 0.0f, u_lobe = 0.0f;
    for (int i = 0; i < kNumLobes; ++i) {
        if (pr[i] <= 0.0f) continue;
        if (uc < acc + pr[i] || lobe < 0) {
            lobe = i;
            u_lobe = std::clamp((uc - acc) / pr[i], 0.0f, 0.99999994f);
            if (uc < acc + pr[i]) break;
        }
        acc += pr[i];
    }
    if (lobe < 0) return std::nullopt;
    std::optional<BsdfSample> s;
    switch (lobe) {
        case kSheen:
        case kMetalMs:
        case kDiffuse: {
            Vec3 wi = DiffuseLobe::sample(wo, u);
            s = BsdfSample{wi, Vec3(0.0f), 0.0f, false, false, 1.0f};
            break;
        }
        case kCoat:
            s = coat_.sample(to_coat(wo), u);
            if (s && coat_tilted_) {
                const float cos_coat = std::fabs(s->wi.z);
                s->wi = coat_frame_.from_local(s->wi);
                // A tilted coat's reflection below the base surface is not reflection: none.
                if (wo.z * s->wi.z <= 0.0f) return std::nullopt;
                // A delta's value carries 1 / |cos|: of the shading frame the integrator uses.
                if (s->specular) s->f *= cos_coat / std::fabs(s->wi.z);
            }
            break;
        case kMetal: s = metal_.sample(wo, u); break;
        case kSpec: s = spec_.sample(wo, u); break;
        case kTrans: s = p_.thin_walled ? thin_.sample(wo, u, u_lobe) : glass_.sample(wo, u, u_lobe); break;
        default: break;
    }
    if (!s || s->wi.z == 0.0f) return std::nullopt;
    if (s->specular) {
        // A delta lobe: its value carries the weights of the layers and mixture around it.
        float w = pr[lobe];
        if (!(w > 0.0f)) return std::nullopt;
        const float mo = std::fabs(wo.z), mi = std::fabs(s->wi.z);
        float layers = lobe == kCoat ? sheen_scale(mo) * sheen_scale(mi) : layer_scale(wo) * layer_scale(s->wi);
        float mix = lobe == kMetal ? metal_w_ : lobe == kSpec ? dielectric_w_ : lobe == kTrans ? trans_w_ : p_.clearcoat;
        s->f *= layers * mix;
        s->pdf *= w;
        return s;
    }
    s->f = eval(wo, s->wi);
    s->pdf = pdf(wo, s->wi);
    if (!(s->pdf > 0.0f)) return std::nullopt;
    return s;
}

template class PbrBsdfT<true>;
template class PbrBsdfT<false>;

}  // namespace ptcr
