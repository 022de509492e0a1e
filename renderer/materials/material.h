#pragma once
// Baked materials and the BSDF they produce at a hit. BSDFs are a closed set dispatched with
// std::visit (no virtual calls on the hot path): plain Lambertian, or the full glTF PBR model.
#include <optional>
#include <variant>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"
#include "renderer/scene/effects.h"
#include "renderer/materials/lobes.h"
#include "renderer/materials/pbr_bsdf.h"
#include "renderer/geometry/float_util.h"
#include "renderer/sampling/sampling.h"

namespace ptcr {

/// A material as the renderer uses it: the description's factors, with texture slots kept.
struct Material {
    MaterialDesc desc;
    Vec3 base_color{0.8f};
    Vec3 emission{0.0f};
    bool two_sided_emission = false;
    bool is_plain_diffuse = true;  ///< no specular, metal, transmission, coat, sheen or textures
    bool has_alpha = false;        ///< mask or blend with alpha < 1 somewhere
    int32_t interior_medium = -1;  ///< volumetric: index of its interior medium (-1 = clear)
    /// An invisible boundary of a medium (volumetric, transmission 1, IOR 1, untinted, no other
    /// lobes): with media, paths and shadow rays cross it without a bounce (medium.cpp).
    bool index_matched = false;
    bool is_emissive() const { return emission.x > 0 || emission.y > 0 || emission.z > 0; }
    /// Emits a radiance that light sampling can find: any emitter, textured ones included
    /// (renderer/lights/area_lights.h), except unlit materials (they show their colour and
    /// light nothing).
    bool sampled_as_light() const { return is_emissive() && !desc.unlit; }
    /// Thick (volumetric) transmission: light refracts into a medium and is absorbed over distance.
    bool is_volumetric() const { return desc.transmission > 0.0f && desc.thickness > 0.0f; }
};

/// Each channel clamped to [0, hi]; non-finite channels become 0.
Vec3 sanitize_color(const Vec3& c, float hi);
/// v clamped to [lo, hi]; `fallback` when v is not finite.
float sanitize(float v, float lo, float hi, float fallback);
/// Bakes a material description: clamps every parameter into its valid range (one warning per
/// material), drops texture references beyond `n_textures`, records the effects it calls for.
Material bake_material(const MaterialDesc& in, size_t n_textures, const FileLoc& loc,
                       Diagnostics& diag, EffectSet& effects);

/// Lambertian reflection with albedo in [0,1], in the local frame.
struct DiffuseBsdf {
    Vec3 albedo;
    Vec3 eval(const Vec3& wo, const Vec3& wi) const { return DiffuseLobe::eval(wo, wi, albedo); }
    float pdf(const Vec3& wo, const Vec3& wi) const { return DiffuseLobe::pdf(wo, wi); }
    std::optional<BsdfSample> sample(const Vec3& wo, Vec2 u, float) const {
        if (wo.z == 0) return std::nullopt;
        Vec3 wi = DiffuseLobe::sample(wo, u);
        float p = DiffuseLobe::pdf(wo, wi);
        if (!(p > 0)) return std::nullopt;
        return BsdfSample{wi, albedo * kInvPi, p, false, false, 1.0f};
    }
    bool is_specular() const { return false; }
};

/// The closed set of BSDFs, from the cheapest: plain diffuse, the glTF model's base lobes only
/// (no sheen, clear coat or transmission), the full model.
using BsdfVariant = std::variant<DiffuseBsdf, PbrBaseBsdf, PbrBsdf>;

/// A BSDF at a surface point: the lobes plus the shading frame. For opaque and thin materials
/// the frame is flipped to the side of wo (two-sided shading); volumetric materials keep the
/// authored outward normal so that wo.z < 0 means "inside". Light only reflects when wi is on
/// wo's geometric side and only transmits when it is not, so shading normals never leak light.
class Bsdf {
public:
    /// `coat_ns`: the clear coat's own shading normal in world space ((0, 0, 0): the same as ns).
    Bsdf(BsdfVariant lobes, const Vec3& ns, const Vec3& ng, const Vec3& wo_world, bool two_sided,
         const Vec3& coat_ns = Vec3(0.0f))
        : lobes_(std::move(lobes)), ng_(ng) {
        if (two_sided && glm::dot(wo_world, ng_) < 0) ng_ = -ng_;
        Vec3 n = glm::dot(ns, ng_) < 0 ? -ns : ns;
        frame_ = Frame::from_z(n);
        if (coat_ns != Vec3(0.0f))
            if (auto* pbr = std::get_if<PbrBsdf>(&lobes_)) {
                Vec3 c = frame_.to_local(coat_ns);
                pbr->set_coat_normal(c.z < 0 ? -c : c);  // on the side of the shading normal
            }
    }
    Vec3 eval(const Vec3& wo_w, const Vec3& wi_w) const {
        Vec3 wo = frame_.to_local(wo_w), wi = frame_.to_local(wi_w);
        const float ci = glm::dot(wi_w, ng_);
        // Which side of the true surface a grazing wi is on is unknown: nothing goes there.
        if (std::fabs(ci) <= kCosineRoundoff) return Vec3(0.0f);
        bool refl_geo = ci * glm::dot(wo_w, ng_) > 0;
        if (refl_geo != (wo.z * wi.z > 0)) return Vec3(0.0f);
        return std::visit([&](const auto& l) { return l.eval(wo, wi); }, lobes_);
    }
    float pdf(const Vec3& wo_w, const Vec3& wi_w) const {
        Vec3 wo = frame_.to_local(wo_w), wi = frame_.to_local(wi_w);
        return std::visit([&](const auto& l) { return l.pdf(wo, wi); }, lobes_);
    }
    std::optional<BsdfSample> sample(const Vec3& wo_w, Vec2 u, float uc) const {
        Vec3 wo = frame_.to_local(wo_w);
        auto s = std::visit([&](const auto& l) { return l.sample(wo, u, uc); }, lobes_);
        if (!s) return std::nullopt;
        bool refl_loc = wo.z * s->wi.z > 0;
        s->wi = frame_.from_local(s->wi);
        const float ci = glm::dot(s->wi, ng_);
        bool refl_geo = ci * glm::dot(wo_w, ng_) > 0;
        // Crossed the true surface the wrong way, or too close to it to tell.
        if (refl_geo != refl_loc || std::fabs(ci) <= kCosineRoundoff) s->f = Vec3(0.0f);
        return s;
    }
    /// |cos| between wi and the shading normal.
    float abs_cos(const Vec3& wi_w) const { return std::fabs(glm::dot(wi_w, frame_.z)); }
    bool is_specular() const {
        return std::visit([](const auto& l) { return l.is_specular(); }, lobes_);
    }
    const Vec3& shading_normal() const { return frame_.z; }

private:
    BsdfVariant lobes_;
    Vec3 ng_;
    Frame frame_;
};

}  // namespace ptcr
