#pragma once
// BSDF lobes in the local shading frame (z = shading normal). Each has eval (BSDF value, no
// cosine), pdf (solid angle) and sample. Smooth (delta) variants report specular samples and
// evaluate to zero elsewhere.
#include <optional>

#include "engine/math.h"
#include "renderer/materials/dielectric_tables.h"
#include "renderer/materials/microfacet.h"
#include "renderer/sampling/sampling.h"

namespace ptcr {

/// Direction sampled from a BSDF. `f` is the BSDF value (for specular samples, the value that
/// makes f * |cos| / pdf the sample weight).
struct BsdfSample {
    Vec3 wi;
    Vec3 f;
    float pdf;
    bool specular = false;
    bool transmission = false;
    float eta = 1.0f;  ///< relative IOR crossed (1 for reflection)
};

/// Lambertian reflection on the side of wo.
struct DiffuseLobe {
    static Vec3 eval(const Vec3& wo, const Vec3& wi, const Vec3& albedo) {
        return (wo.z * wi.z > 0) ? albedo * kInvPi : Vec3(0.0f);
    }
    static float pdf(const Vec3& wo, const Vec3& wi) {
        return (wo.z * wi.z > 0) ? std::fabs(wi.z) * kInvPi : 0.0f;
    }
    static Vec3 sample(const Vec3& wo, Vec2 u) {
        Vec3 wi = sample_cosine_hemisphere(u);
        if (wo.z < 0) wi.z = -wi.z;
        return wi;
    }
};

/// GGX reflection with Schlick Fresnel (f0, f90), on the side of wo. Sampling: visible
/// normals. Smooth when alpha is tiny: a mirror with the Fresnel at wo.
struct GgxReflectionLobe {
    GgxDistribution dist;
    Vec3 f0, f90;

    Vec3 eval(const Vec3& wo, const Vec3& wi) const {
        Vec3 w_o, w_i, wm;
        if (!upper_half_vector(wo, wi, &w_o, &w_i, &wm)) return Vec3(0.0f);
        Vec3 F = fresnel_schlick(f0, f90, glm::dot(w_o, wm));
        return dist.d(wm) * dist.g(w_o, w_i) * F / (4.0f * w_o.z * w_i.z);
    }
    float pdf(const Vec3& wo, const Vec3& wi) const {
        Vec3 w_o, w_i, wm;
        if (!upper_half_vector(wo, wi, &w_o, &w_i, &wm)) return 0.0f;
        return dist.d_visible(w_o, wm) / (4.0f * std::fabs(glm::dot(w_o, wm)));
    }
    std::optional<BsdfSample> sample(const Vec3& wo, Vec2 u) const {
        if (wo.z == 0) return std::nullopt;
        const float s = wo.z < 0 ? -1.0f : 1.0f;
        Vec3 w_o = s * wo;
        if (dist.effectively_smooth()) {
            Vec3 wi(-wo.x, -wo.y, wo.z);
            Vec3 F = fresnel_schlick(f0, f90, w_o.z);
            return BsdfSample{wi, F / std::fabs(wi.z), 1.0f, true, false, 1.0f};
        }
        Vec3 wm = dist.sample_visible(w_o, u);
        Vec3 wi = reflect(w_o, wm);
        if (wi.z <= 0) return std::nullopt;
        float p = dist.d_visible(w_o, wm) / (4.0f * std::fabs(glm::dot(w_o, wm)));
        Vec3 F = fresnel_schlick(f0, f90, glm::dot(w_o, wm));
        Vec3 f = dist.d(wm) * dist.g(w_o, wi) * F / (4.0f * w_o.z * wi.z);
        return BsdfSample{s * wi, f, p, false, false, 1.0f};
    }

private:
    // Reflection on wo's side, mirrored to the upper hemisphere: the directions and their
    // half vector. False for smooth lobes, opposite sides or a degenerate half vector.
    bool upper_half_vector(const Vec3& wo, const Vec3& wi, Vec3* w_o, Vec3* w_i, Vec3* wm) const {
        if (dist.effectively_smooth() || wo.z * wi.z <= 0) return false;
        Vec3 h = wo + wi;
        if (glm::dot(h, h) == 0.0f) return false;
        const float s = wo.z < 0 ? -1.0f : 1.0f;
        *w_o = s * wo;
        *w_i = s * wi;
        *wm = s * glm::normalize(h);
        return true;
    }
};

/// A dielectric interface with exact Fresnel reflection and refraction (pbrt-v4's
/// DielectricBxDF): smooth or GGX-rough, total internal reflection included. `eta` is the
/// interior IOR over the exterior's; wo.z < 0 means wo is inside. `tint` multiplies
/// transmission at each crossing. `ms` (renderer/materials/dielectric_tables.h), when on, adds
/// the multiple-scattering lobe that gives a rough interface back the energy single
/// scattering loses; it is sampled with the probability of that lost energy.
struct DielectricLobe {
    GgxDistribution dist;
    float eta;
    Vec3 tint{1.0f};
    DielectricMs ms{};

    Vec3 eval(const Vec3& wo, const Vec3& wi) const;
    float pdf(const Vec3& wo, const Vec3& wi) const;
    std::optional<BsdfSample> sample(const Vec3& wo, Vec2 u, float uc) const;

    /// The lobe is on for rough interfaces only (smooth ones lose nothing and are a delta).
    bool has_ms() const { return ms.on && eta != 1.0f && !dist.effectively_smooth(); }

private:
    Vec3 eval_single(const Vec3& wo, const Vec3& wi) const;
    float pdf_single(const Vec3& wo, const Vec3& wi) const;
    std::optional<BsdfSample> sample_single(const Vec3& wo, Vec2 u, float uc) const;
    /// The multiple-scattering lobe's value and its own (normalized) density at wi; `g_o` is
    /// 1 - E(wo), its share of the energy.
    Vec3 eval_ms(const Vec3& wo, const Vec3& wi, float g_o) const;
    float pdf_ms(const Vec3& wo, const Vec3& wi) const;
    float g(bool inside, float mu) const;
};

/// A thin dielectric slab (glTF thin-walled transmission): light reflects with the slab's
/// total reflectance or passes straight through (no bending). Rough slabs blur both with GGX:
/// transmission mirrors the reflection lobe through the surface plane.
/// With `ms_on` (set_energy_compensation) a multiple-scattering lobe gives back what single
/// scattering loses, 1 - E(mu) with E the GGX albedo at F = 1 (both sides alike, so it is
/// symmetric and reciprocal): diffuse in shape, reflected with the slab's average reflectance
/// `ms_refl` and transmitted (tinted) otherwise.
struct ThinDielectricLobe {
    GgxDistribution dist;
    float eta;
    Vec3 tint{1.0f};
    bool ms_on = false;
    float ms_r = 0.0f, ms_scale = 0.0f, ms_refl = 0.0f;

    /// Turns the multiple-scattering lobe on for perceptual roughness r (from the BSDF tables).
    void set_energy_compensation(float r);
    Vec3 eval(const Vec3& wo, const Vec3& wi) const;
    float pdf(const Vec3& wo, const Vec3& wi) const;
    std::optional<BsdfSample> sample(const Vec3& wo, Vec2 u, float uc) const;

private:
    Vec3 eval_single(const Vec3& wo, const Vec3& wi) const;
    float pdf_single(const Vec3& wo, const Vec3& wi) const;
    std::optional<BsdfSample> sample_single(const Vec3& wo, Vec2 u, float uc) const;
    float g(float mu) const;  ///< 1 - E(|mu|)
};

/// Charlie sheen (Estevez and Kulla 2017) with the glTF sample viewer's visibility term;
/// sampled with a cosine distribution.
struct SheenLobe {
    Vec3 color;
    float roughness;  ///< perceptual, clamped to >= 0.07
    Vec3 eval(const Vec3& wo, const Vec3& wi) const;
    static float pdf(const Vec3& wo, const Vec3& wi) { return DiffuseLobe::pdf(wo, wi); }
};
/// The sheen BRDF for colour 1 (used to build the albedo table).
float sheen_brdf(float roughness, const Vec3& wo, const Vec3& wi);

}  // namespace ptcr
