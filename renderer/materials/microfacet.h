#pragma once
// The Trowbridge-Reitz (GGX) microfacet distribution with height-correlated Smith masking and
// visible-normal sampling. All directions are in the local shading frame (z = normal).
#include <algorithm>
#include <cmath>

#include "engine/math.h"
#include "renderer/sampling/sampling.h"

namespace ptcr {

inline float cos2_theta(const Vec3& w) { return w.z * w.z; }
inline float sin2_theta(const Vec3& w) { return std::max(0.0f, 1.0f - w.z * w.z); }
inline float tan2_theta(const Vec3& w) { return sin2_theta(w) / cos2_theta(w); }

/// Isotropic GGX with roughness parameter alpha (glTF: alpha = roughness^2). Alphas below
/// kMinAlpha are treated as a perfect mirror by the BSDFs that use this.
struct GgxDistribution {
    static constexpr float kMinAlpha = 1e-4f;
    float alpha;

    explicit GgxDistribution(float a) : alpha(std::max(a, kMinAlpha)) {}
    bool effectively_smooth() const { return alpha <= 1e-3f; }

    float d(const Vec3& wm) const {
        float c2 = cos2_theta(wm);
        if (!(c2 > 0.0f)) return 0.0f;
        float t2 = tan2_theta(wm);
        if (std::isinf(t2)) return 0.0f;
        float a2 = alpha * alpha;
        float e = 1.0f + t2 / a2;
        return 1.0f / (kPi * a2 * c2 * c2 * e * e);
    }
    float lambda(const Vec3& w) const {
        float t2 = tan2_theta(w);
        if (std::isinf(t2) || std::isnan(t2)) return 0.0f;
        return 0.5f * (std::sqrt(1.0f + alpha * alpha * t2) - 1.0f);
    }
    float g1(const Vec3& w) const { return 1.0f / (1.0f + lambda(w)); }
    /// Height-correlated masking-shadowing.
    float g(const Vec3& wo, const Vec3& wi) const { return 1.0f / (1.0f + lambda(wo) + lambda(wi)); }
    /// Density of visible normals seen from w: G1(w) / |cos w| * D(wm) * |w . wm|.
    float d_visible(const Vec3& w, const Vec3& wm) const {
        float c = std::fabs(w.z);
        if (!(c > 0.0f)) return 0.0f;
        return g1(w) / c * d(wm) * std::fabs(glm::dot(w, wm));
    }
    /// Samples a visible normal seen from w (Heitz 2018, with the spherical-cap formulation of
    /// Dupuy and Benyoub 2023). The result has wm.z >= 0 when w.z >= 0.
    Vec3 sample_visible(const Vec3& w, Vec2 u) const {
        // Stretch to the hemisphere configuration; flip w to the upper side.
        Vec3 wh = glm::normalize(Vec3(alpha * w.x, alpha * w.y, w.z));
        if (wh.z < 0) wh = -wh;
        // Sample the spherical cap above -wh.z.
        float phi = 2.0f * kPi * u.x;
        float z = (1.0f - u.y) * (1.0f + wh.z) - wh.z;
        float sin_t = safe_sqrt(1.0f - z * z);
        Vec3 c(sin_t * std::cos(phi), sin_t * std::sin(phi), z);
        Vec3 h = c + wh;
        // Unstretch.
        Vec3 wm(alpha * h.x, alpha * h.y, std::max(1e-6f, h.z));
        return glm::normalize(wm);
    }
};

/// Unpolarized Fresnel reflectance of a dielectric interface; eta = n_transmitted / n_incident,
/// cos_i may be negative (incident from the inside: eta is inverted). 1 under total internal
/// reflection.
inline float fresnel_dielectric(float cos_i, float eta) {
    cos_i = std::clamp(cos_i, -1.0f, 1.0f);
    if (cos_i < 0) {
        eta = 1.0f / eta;
        cos_i = -cos_i;
    }
    float sin2_i = 1.0f - cos_i * cos_i;
    float sin2_t = sin2_i / (eta * eta);
    if (sin2_t >= 1.0f) return 1.0f;
    float cos_t = safe_sqrt(1.0f - sin2_t);
    float r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    float r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    return 0.5f * (r_parl * r_parl + r_perp * r_perp);
}

/// Schlick's approximation with explicit f0 and f90 (glTF's conductor and specular Fresnel).
inline Vec3 fresnel_schlick(const Vec3& f0, const Vec3& f90, float cos_theta) {
    float m = std::clamp(1.0f - std::fabs(cos_theta), 0.0f, 1.0f);
    float m2 = m * m;
    return f0 + (f90 - f0) * (m2 * m2 * m);
}

/// Reflectance at normal incidence of a dielectric of index `ior` in air.
inline float f0_from_ior(float ior) {
    float r = (ior - 1.0f) / (ior + 1.0f);
    return r * r;
}

inline Vec3 reflect(const Vec3& wo, const Vec3& n) { return -wo + 2.0f * glm::dot(wo, n) * n; }

/// Refracts wi through the surface with normal n (same side as wi) and relative index eta
/// (n_t / n_i). Returns false under total internal reflection.
inline bool refract(const Vec3& wi, Vec3 n, float eta, float* eta_p, Vec3* wt) {
    float cos_i = glm::dot(n, wi);
    if (cos_i < 0) {
        eta = 1.0f / eta;
        cos_i = -cos_i;
        n = -n;
    }
    float sin2_i = std::max(0.0f, 1.0f - cos_i * cos_i);
    float sin2_t = sin2_i / (eta * eta);
    if (sin2_t >= 1.0f) return false;
    float cos_t = safe_sqrt(1.0f - sin2_t);
    *wt = -wi / eta + (cos_i / eta - cos_t) * n;
    if (eta_p) *eta_p = eta;
    return true;
}

}  // namespace ptcr
