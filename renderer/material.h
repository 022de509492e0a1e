#pragma once
// Baked materials and the BSDFs they produce at a hit. BSDFs are a closed set dispatched with
// std::visit, so the hot path has no virtual calls; new lobes join the variant.
#include <optional>
#include <variant>

#include "engine/math.h"
#include "renderer/sampling.h"

namespace ptcr {

struct Material {
    Vec3 base_color{0.8f};
    Vec3 emission{0.0f};
    bool two_sided_emission = false;
    bool is_emissive() const { return emission.x > 0 || emission.y > 0 || emission.z > 0; }
};

/// Direction sampled from a BSDF. `f` is the BSDF value (not divided by the pdf).
struct BsdfSample {
    Vec3 wi;
    Vec3 f;
    float pdf;
    bool specular = false;
};

/// Lambertian reflection, albedo in [0,1]. Works in the local frame (z = shading normal on the
/// side of wo).
struct DiffuseBsdf {
    Vec3 albedo;
    Vec3 eval(const Vec3& wo, const Vec3& wi) const {
        return (wo.z > 0 && wi.z > 0) ? albedo * kInvPi : Vec3(0.0f);
    }
    float pdf(const Vec3& wo, const Vec3& wi) const {
        return (wo.z > 0 && wi.z > 0) ? cosine_hemisphere_pdf(wi.z) : 0.0f;
    }
    std::optional<BsdfSample> sample(const Vec3& wo, Vec2 u) const {
        if (wo.z <= 0) return std::nullopt;
        Vec3 wi = sample_cosine_hemisphere(u);
        float p = cosine_hemisphere_pdf(wi.z);
        if (!(p > 0)) return std::nullopt;
        return BsdfSample{wi, albedo * kInvPi, p, false};
    }
};

using BsdfLobe = std::variant<DiffuseBsdf>;

/// A BSDF at a surface point: the lobe plus the shading frame. The frame's z axis and the
/// geometric normal are flipped to the side of wo; reflection additionally requires wi to be
/// on that side geometrically, so shading normals never let light through a surface.
class Bsdf {
public:
    Bsdf(const BsdfLobe& lobe, const Vec3& ns, const Vec3& ng, const Vec3& wo_world)
        : lobe_(lobe), ng_(ng) {
        if (glm::dot(wo_world, ng_) < 0) { ng_ = -ng_; }
        Vec3 n = glm::dot(ns, ng_) < 0 ? -ns : ns;
        frame_ = Frame::from_z(n);
    }
    Vec3 eval(const Vec3& wo_w, const Vec3& wi_w) const {
        if (glm::dot(wi_w, ng_) <= 0) return Vec3(0.0f);
        Vec3 wo = frame_.to_local(wo_w), wi = frame_.to_local(wi_w);
        return std::visit([&](const auto& l) { return l.eval(wo, wi); }, lobe_);
    }
    float pdf(const Vec3& wo_w, const Vec3& wi_w) const {
        Vec3 wo = frame_.to_local(wo_w), wi = frame_.to_local(wi_w);
        return std::visit([&](const auto& l) { return l.pdf(wo, wi); }, lobe_);
    }
    std::optional<BsdfSample> sample(const Vec3& wo_w, Vec2 u) const {
        Vec3 wo = frame_.to_local(wo_w);
        auto s = std::visit([&](const auto& l) { return l.sample(wo, u); }, lobe_);
        if (!s) return std::nullopt;
        s->wi = frame_.from_local(s->wi);
        if (glm::dot(s->wi, ng_) <= 0) s->f = Vec3(0.0f);  // below the true surface
        return s;
    }
    /// |cos| between wi and the shading normal.
    float abs_cos(const Vec3& wi_w) const { return std::fabs(glm::dot(wi_w, frame_.z)); }
    bool is_specular() const { return false; }

private:
    BsdfLobe lobe_;
    Vec3 ng_;
    Frame frame_;
};

}  // namespace ptcr
