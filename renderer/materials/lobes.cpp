#include "renderer/materials/lobes.h"

#include "renderer/materials/bsdf_tables.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

namespace {
Vec3 face_forward_z(const Vec3& v) { return v.z < 0 ? -v : v; }
}  // namespace

// ---- DielectricLobe ------------------------------------------------------------------------

Vec3 DielectricLobe::eval_single(const Vec3& wo, const Vec3& wi) const {
    if (eta == 1.0f || dist.effectively_smooth()) return Vec3(0.0f);
    float co = wo.z, ci = wi.z;
    if (co == 0 || ci == 0) return Vec3(0.0f);
    bool refl = co * ci > 0;
    float etap = refl ? 1.0f : (co > 0 ? eta : 1.0f / eta);
    Vec3 wm = wi * etap + wo;
    if (glm::dot(wm, wm) == 0.0f) return Vec3(0.0f);
    wm = face_forward_z(glm::normalize(wm));
    if (glm::dot(wm, wi) * ci < 0 || glm::dot(wm, wo) * co < 0) return Vec3(0.0f);
    float F = fresnel_dielectric(glm::dot(wo, wm), eta);
    if (refl) return Vec3(dist.d(wm) * dist.g(wo, wi) * F / std::fabs(4.0f * ci * co));
    float denom = glm::dot(wi, wm) + glm::dot(wo, wm) / etap;
    denom = denom * denom * ci * co;
    float ft = dist.d(wm) * (1.0f - F) * dist.g(wo, wi) *
               std::fabs(glm::dot(wi, wm) * glm::dot(wo, wm) / denom);
    return tint * (ft / (etap * etap));  // radiance is compressed into the denser medium
}

float DielectricLobe::pdf_single(const Vec3& wo, const Vec3& wi) const {
    if (eta == 1.0f || dist.effectively_smooth()) return 0.0f;
    float co = wo.z, ci = wi.z;
    if (co == 0 || ci == 0) return 0.0f;
    bool refl = co * ci > 0;
    float etap = refl ? 1.0f : (co > 0 ? eta : 1.0f / eta);
    Vec3 wm = wi * etap + wo;
    if (glm::dot(wm, wm) == 0.0f) return 0.0f;
    wm = face_forward_z(glm::normalize(wm));
    if (glm::dot(wm, wi) * ci < 0 || glm::dot(wm, wo) * co < 0) return 0.0f;
    float R = fresnel_dielectric(glm::dot(wo, wm), eta), T = 1.0f - R;
    if (refl) return dist.d_visible(wo, wm) / (4.0f * std::fabs(glm::dot(wo, wm))) * R;
    float denom = glm::dot(wi, wm) + glm::dot(wo, wm) / etap;
    float dwm_dwi = std::fabs(glm::dot(wi, wm)) / (denom * denom);
    return dist.d_visible(wo, wm) * dwm_dwi * T;
}

std::optional<BsdfSample> DielectricLobe::sample_single(const Vec3& wo, Vec2 u, float uc) const {
    if (wo.z == 0) return std::nullopt;
    if (eta == 1.0f || dist.effectively_smooth()) {
        float R = fresnel_dielectric(wo.z, eta), T = 1.0f - R;
        if (uc < R) {
            Vec3 wi(-wo.x, -wo.y, wo.z);
            return BsdfSample{wi, Vec3(R / std::fabs(wi.z)), R, true, false, 1.0f};
        }
        Vec3 wi;
        float etap;
        if (!refract(wo, Vec3(0, 0, 1), eta, &etap, &wi) || wi.z == 0) return std::nullopt;
        Vec3 ft = tint * (T / std::fabs(wi.z) / (etap * etap));
        return BsdfSample{wi, ft, T, true, true, etap};
    }
    Vec3 wm = dist.sample_visible(wo, u);
    float R = fresnel_dielectric(glm::dot(wo, wm), eta), T = 1.0f - R;
    if (uc < R) {
        Vec3 wi = reflect(wo, wm);
        if (wo.z * wi.z <= 0) return std::nullopt;
        float p = dist.d_visible(wo, wm) / (4.0f * std::fabs(glm::dot(wo, wm))) * R;
        Vec3 f(dist.d(wm) * dist.g(wo, wi) * R / std::fabs(4.0f * wi.z * wo.z));
        return BsdfSample{wi, f, p, false, false, 1.0f};
    }
    float etap;
    Vec3 wi;
    if (!refract(wo, wm, eta, &etap, &wi) || wo.z * wi.z >= 0 || wi.z == 0) return std::nullopt;
    float denom = glm::dot(wi, wm) + glm::dot(wo, wm) / etap;
    float denom2 = denom * denom;
    float dwm_dwi = std::fabs(glm::dot(wi, wm)) / denom2;
    float p = dist.d_visible(wo, wm) * dwm_dwi * T;
    float ft = T * dist.d(wm) * dist.g(wo, wi) *
               std::fabs(glm::dot(wi, wm) * glm::dot(wo, wm) / (wi.z * wo.z * denom2));
    return BsdfSample{wi, tint * (ft / (etap * etap)), p, false, true, etap};
}

namespace {
// A direction from a lobe mixed with its multiple-scattering lobe: with probability p_ms a
// cosine-distributed one, on wo's side with probability p_refl (reflection) and on the other
// otherwise; else single scattering's, from `single(uc rescaled)`. None for wi.z = 0 or when
// single scattering gives nothing.
template <class Single>
std::optional<Vec3> mixed_direction(const Vec3& wo, Vec2 u, float uc, float p_ms, float p_refl, const Single& single) {
    Vec3 wi;
    if (uc < p_ms) {
        wi = sample_cosine_hemisphere(u);
        if ((uc / p_ms < p_refl) != (wo.z > 0)) wi.z = -wi.z;
    } else {
        auto s = single(std::min((uc - p_ms) / (1.0f - p_ms), 0x1.fffffep-1f));
        if (!s) return std::nullopt;
        wi = s->wi;
    }
    if (wi.z == 0) return std::nullopt;
    return wi;
}
}  // namespace

// The multiple-scattering lobe (renderer/materials/dielectric_tables.h).
float DielectricLobe::g(bool inside, float mu) const {
    return std::max(0.0f, 1.0f - dielectric_tables().albedo(inside, std::fabs(mu), ms.r, eta));
}

Vec3 DielectricLobe::eval_ms(const Vec3& wo, const Vec3& wi, float g_o) const {
    const bool out_o = wo.z > 0, out_i = wi.z > 0;
    const float gi = g(!out_i, wi.z);
    if (out_o == out_i) return Vec3((out_o ? ms.refl_out : ms.refl_in) * g_o * gi);
    return tint * ((out_o ? ms.trans_oi : ms.trans_io) * g_o * gi);
}

float DielectricLobe::pdf_ms(const Vec3& wo, const Vec3& wi) const {
    const bool out_o = wo.z > 0;
    const float p_refl = out_o ? ms.p_refl_out : ms.p_refl_in;
    return ((wo.z > 0) == (wi.z > 0) ? p_refl : 1.0f - p_refl) * std::fabs(wi.z) * kInvPi;
}

Vec3 DielectricLobe::eval(const Vec3& wo, const Vec3& wi) const {
    Vec3 f = eval_single(wo, wi);
    if (has_ms() && wo.z != 0 && wi.z != 0) f += eval_ms(wo, wi, g(wo.z < 0, wo.z));
    return f;
}

float DielectricLobe::pdf(const Vec3& wo, const Vec3& wi) const {
    if (!has_ms() || wo.z == 0 || wi.z == 0) return pdf_single(wo, wi);
    const float p_ms = g(wo.z < 0, wo.z);
    return (1.0f - p_ms) * pdf_single(wo, wi) + p_ms * pdf_ms(wo, wi);
}

std::optional<BsdfSample> DielectricLobe::sample(const Vec3& wo, Vec2 u, float uc) const {
    if (!has_ms() || wo.z == 0) return sample_single(wo, u, uc);
    // Choose the lost energy's lobe with its share of the energy, then re-use uc.
    const auto w = mixed_direction(wo, u, uc, g(wo.z < 0, wo.z), wo.z > 0 ? ms.p_refl_out : ms.p_refl_in,
                                   [&](float uc2) { return sample_single(wo, u, uc2); });
    if (!w) return std::nullopt;
    const Vec3 wi = *w;
    const float p = pdf(wo, wi);
    if (!(p > 0.0f)) return std::nullopt;
    const bool transmission = (wo.z > 0) != (wi.z > 0);
    const float etap = transmission ? (wo.z > 0 ? eta : 1.0f / eta) : 1.0f;
    return BsdfSample{wi, eval(wo, wi), p, false, transmission, etap};
}

// ---- ThinDielectricLobe --------------------------------------------------------------------

namespace {
// Total reflectance of a slab with two identical interfaces (all internal bounces summed).
float slab_reflectance(float cos_o, float eta) {
    float R = fresnel_dielectric(std::fabs(cos_o), eta), T = 1.0f - R;
    if (R < 1.0f) R += T * T * R / (1.0f - R * R);
    return R;
}
}  // namespace

Vec3 ThinDielectricLobe::eval_single(const Vec3& wo, const Vec3& wi) const {
    if (dist.effectively_smooth() || wo.z == 0 || wi.z == 0) return Vec3(0.0f);
    bool refl = wo.z * wi.z > 0;
    Vec3 w_o = face_forward_z(wo);
    Vec3 w_i = refl ? face_forward_z(wi) : face_forward_z(Vec3(wi.x, wi.y, -wi.z));
    Vec3 wm = glm::normalize(w_o + w_i);
    float R = slab_reflectance(glm::dot(w_o, wm), eta);
    float f = dist.d(wm) * dist.g(w_o, w_i) / (4.0f * w_o.z * w_i.z);
    return refl ? Vec3(f * R) : tint * (f * (1.0f - R));
}

float ThinDielectricLobe::pdf_single(const Vec3& wo, const Vec3& wi) const {
    if (dist.effectively_smooth() || wo.z == 0 || wi.z == 0) return 0.0f;
    bool refl = wo.z * wi.z > 0;
    Vec3 w_o = face_forward_z(wo);
    Vec3 w_i = refl ? face_forward_z(wi) : face_forward_z(Vec3(wi.x, wi.y, -wi.z));
    Vec3 wm = glm::normalize(w_o + w_i);
    float R = slab_reflectance(glm::dot(w_o, wm), eta);
    float p = dist.d_visible(w_o, wm) / (4.0f * std::fabs(glm::dot(w_o, wm)));
    return p * (refl ? R : 1.0f - R);
}

std::optional<BsdfSample> ThinDielectricLobe::sample_single(const Vec3& wo, Vec2 u, float uc) const {
    if (wo.z == 0) return std::nullopt;
    const float s = wo.z < 0 ? -1.0f : 1.0f;
    Vec3 w_o = s * wo;
    if (dist.effectively_smooth()) {
        float R = slab_reflectance(w_o.z, eta), T = 1.0f - R;
        if (uc < R) return BsdfSample{Vec3(-wo.x, -wo.y, wo.z), Vec3(R / w_o.z), R, true, false, 1.0f};
        return BsdfSample{-wo, tint * (T / w_o.z), T, true, true, 1.0f};
    }
    Vec3 wm = dist.sample_visible(w_o, u);
    Vec3 wr = reflect(w_o, wm);
    if (wr.z <= 0) return std::nullopt;
    float R = slab_reflectance(glm::dot(w_o, wm), eta);
    float p = dist.d_visible(w_o, wm) / (4.0f * std::fabs(glm::dot(w_o, wm)));
    float f = dist.d(wm) * dist.g(w_o, wr) / (4.0f * w_o.z * wr.z);
    if (uc < R) return BsdfSample{s * wr, Vec3(f * R), p * R, false, false, 1.0f};
    Vec3 wt(wr.x, wr.y, -wr.z);
    return BsdfSample{s * wt, tint * (f * (1.0f - R)), p * (1.0f - R), false, true, 1.0f};
}

void ThinDielectricLobe::set_energy_compensation(float r) {
    if (dist.effectively_smooth()) return;
    const BsdfTables& t = bsdf_tables();
    const float e_avg = t.ggx_avg_a(r) + t.ggx_avg_b(r);
    if (!(e_avg < 1.0f - 1e-5f)) return;
    ms_on = true;
    ms_r = r;
    ms_scale = 1.0f / (kPi * (1.0f - e_avg));
    // Cosine-weighted average of the slab reflectance (8-point midpoint rule in mu^2).
    float refl = 0.0f;
    for (int i = 0; i < 8; ++i) refl += slab_reflectance(std::sqrt((static_cast<float>(i) + 0.5f) / 8.0f), eta);
    ms_refl = refl / 8.0f;
}

float ThinDielectricLobe::g(float mu) const {
    mu = std::fabs(mu);
    const BsdfTables& t = bsdf_tables();
    return std::max(0.0f, 1.0f - t.ggx_a(mu, ms_r) - t.ggx_b(mu, ms_r));
}

Vec3 ThinDielectricLobe::eval(const Vec3& wo, const Vec3& wi) const {
    Vec3 f = eval_single(wo, wi);
    if (ms_on && wo.z != 0 && wi.z != 0) {
        const float m = ms_scale * g(wo.z) * g(wi.z);
        f += wo.z * wi.z > 0 ? Vec3(m * ms_refl) : tint * (m * (1.0f - ms_refl));
    }
    return f;
}

float ThinDielectricLobe::pdf(const Vec3& wo, const Vec3& wi) const {
    if (!ms_on || wo.z == 0 || wi.z == 0) return pdf_single(wo, wi);
    const float p_ms = g(wo.z);
    const float side = wo.z * wi.z > 0 ? ms_refl : 1.0f - ms_refl;
    return (1.0f - p_ms) * pdf_single(wo, wi) + p_ms * side * std::fabs(wi.z) * kInvPi;
}

std::optional<BsdfSample> ThinDielectricLobe::sample(const Vec3& wo, Vec2 u, float uc) const {
    if (!ms_on || wo.z == 0) return sample_single(wo, u, uc);
    const auto w = mixed_direction(wo, u, uc, g(wo.z), ms_refl, [&](float uc2) { return sample_single(wo, u, uc2); });
    if (!w) return std::nullopt;
    const Vec3 wi = *w;
    const float p = pdf(wo, wi);
    if (!(p > 0.0f)) return std::nullopt;
    return BsdfSample{wi, eval(wo, wi), p, false, wo.z * wi.z < 0, 1.0f};
}

// ---- Sheen -----------------------------------------------------------------------------------

namespace {
float lambda_sheen_helper(float x, float alpha_g) {
    float t = (1.0f - alpha_g) * (1.0f - alpha_g);
    float a = glm::mix(21.5473f, 25.3245f, t), b = glm::mix(3.82987f, 3.32435f, t);
    float c = glm::mix(0.19823f, 0.16801f, t), d = glm::mix(-1.97760f, -1.27393f, t);
    float e = glm::mix(-4.32054f, -4.85967f, t);
    return a / (1.0f + b * std::pow(x, c)) + d * x + e;
}
float lambda_sheen(float cos_t, float alpha_g) {
    return std::fabs(cos_t) < 0.5f ? std::exp(lambda_sheen_helper(cos_t, alpha_g))
                                   : std::exp(2.0f * lambda_sheen_helper(0.5f, alpha_g) -
                                              lambda_sheen_helper(1.0f - cos_t, alpha_g));
}
}  // namespace

float sheen_brdf(float roughness, const Vec3& wo, const Vec3& wi) {
    if (wo.z * wi.z <= 0) return 0.0f;
    Vec3 w_o = face_forward_z(wo), w_i = face_forward_z(wi);
    float r = std::clamp(roughness, 0.07f, 1.0f);
    float alpha_g = r * r;
    Vec3 wh = glm::normalize(w_o + w_i);
    float inv_r = 1.0f / alpha_g;
    float sin2h = std::max(0.0f, 1.0f - wh.z * wh.z);
    float D = (2.0f + inv_r) * std::pow(sin2h, 0.5f * inv_r) / (2.0f * kPi);
    float V = 1.0f / ((1.0f + lambda_sheen(w_o.z, alpha_g) + lambda_sheen(w_i.z, alpha_g)) *
                      (4.0f * w_o.z * w_i.z));
    return std::clamp(D * V, 0.0f, 1e4f);
}

Vec3 SheenLobe::eval(const Vec3& wo, const Vec3& wi) const { return color * sheen_brdf(roughness, wo, wi); }

}  // namespace ptcr
