#include "renderer/materials/lobes.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

namespace {
Vec3 face_forward_z(const Vec3& v) { return v.z < 0 ? -v : v; }
}  // namespace

// ---- DielectricLobe ------------------------------------------------------------------------

Vec3 DielectricLobe::eval(const Vec3& wo, const Vec3& wi) const {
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

float DielectricLobe::pdf(const Vec3& wo, const Vec3& wi) const {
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

std::optional<BsdfSample> DielectricLobe::sample(const Vec3& wo, Vec2 u, float uc) const {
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

// ---- ThinDielectricLobe --------------------------------------------------------------------

namespace {
// Total reflectance of a slab with two identical interfaces (all internal bounces summed).
float slab_reflectance(float cos_o, float eta) {
    float R = fresnel_dielectric(std::fabs(cos_o), eta), T = 1.0f - R;
    if (R < 1.0f) R += T * T * R / (1.0f - R * R);
    return R;
}
}  // namespace

Vec3 ThinDielectricLobe::eval(const Vec3& wo, const Vec3& wi) const {
    if (dist.effectively_smooth() || wo.z == 0 || wi.z == 0) return Vec3(0.0f);
    bool refl = wo.z * wi.z > 0;
    Vec3 w_o = face_forward_z(wo);
    Vec3 w_i = refl ? face_forward_z(wi) : face_forward_z(Vec3(wi.x, wi.y, -wi.z));
    Vec3 wm = glm::normalize(w_o + w_i);
    float R = slab_reflectance(glm::dot(w_o, wm), eta);
    float f = dist.d(wm) * dist.g(w_o, w_i) / (4.0f * w_o.z * w_i.z);
    return refl ? Vec3(f * R) : tint * (f * (1.0f - R));
}

float ThinDielectricLobe::pdf(const Vec3& wo, const Vec3& wi) const {
    if (dist.effectively_smooth() || wo.z == 0 || wi.z == 0) return 0.0f;
    bool refl = wo.z * wi.z > 0;
    Vec3 w_o = face_forward_z(wo);
    Vec3 w_i = refl ? face_forward_z(wi) : face_forward_z(Vec3(wi.x, wi.y, -wi.z));
    Vec3 wm = glm::normalize(w_o + w_i);
    float R = slab_reflectance(glm::dot(w_o, wm), eta);
    float p = dist.d_visible(w_o, wm) / (4.0f * std::fabs(glm::dot(w_o, wm)));
    return p * (refl ? R : 1.0f - R);
}

std::optional<BsdfSample> ThinDielectricLobe::sample(const Vec3& wo, Vec2 u, float uc) const {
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
