#include "renderer/lights/punctual.h"

#include <algorithm>
#include <cmath>

namespace ptcr {

std::optional<PunctualLight> PunctualLight::from_desc(const LightDesc& d, const Vec3d& render_origin) {
    PunctualLight l;
    l.kind = d.kind;
    Vec3d p = transform_point(d.transform, Vec3d(0.0));
    Vec3d dir = transform_vector(d.transform, Vec3d(0, 0, -1));
    double len = glm::length(dir);
    if (!is_finite(p) || !(len > 0.0) || !std::isfinite(len)) return std::nullopt;
    l.position = Vec3(p - render_origin);
    l.direction = Vec3(dir / len);
    l.intensity = d.color * d.intensity;
    if (!is_finite(l.intensity) || l.intensity.x < 0 || l.intensity.y < 0 || l.intensity.z < 0)
        return std::nullopt;
    l.range = (d.range > 0.0f && std::isfinite(d.range)) ? d.range : 0.0f;
    if (d.kind == LightDesc::Kind::Spot) {
        float outer = std::clamp(d.outer_cone, 0.0f, 0.5f * kPi);
        float inner = std::clamp(d.inner_cone, 0.0f, outer);
        l.cos_inner = std::cos(inner);
        l.cos_outer = std::cos(outer);
        // KHR_lights_punctual, "Inner and Outer Cone Angles".
        l.angle_scale = 1.0f / std::fmax(0.001f, l.cos_inner - l.cos_outer);
        l.angle_offset = -l.cos_outer * l.angle_scale;
    }
    return l;
}

float PunctualLight::spot_falloff(float cd) const {
    float a = std::clamp(cd * angle_scale + angle_offset, 0.0f, 1.0f);
    return a * a;
}

float PunctualLight::distance_falloff(float d) const {
    float inv = 1.0f / (d * d);
    if (range <= 0.0f) return inv;
    float r = d / range;
    return std::clamp(1.0f - r * r * r * r, 0.0f, 1.0f) * inv;
}

double PunctualLight::power(double scene_radius) const {
    const double i = double(luminance(intensity));
    switch (kind) {
    case LightDesc::Kind::Point: return 4.0 * M_PI * i;
    case LightDesc::Kind::Spot:  // pbrt-v4: full inside the inner cone, half in the falloff
        return 2.0 * M_PI * i * ((1.0 - double(cos_inner)) + double(cos_inner - cos_outer) / 2.0);
    case LightDesc::Kind::Directional: return M_PI * scene_radius * scene_radius * i;
    }
    return 0.0;
}

std::optional<PunctualSample> sample_punctual(const PunctualLight& l, const Vec3& ref, float far_distance) {
    PunctualSample s;
    if (l.kind == LightDesc::Kind::Directional) {
        s.wi = -l.direction;
        s.li = l.intensity;
        s.p = ref + s.wi * far_distance;
        return s;
    }
    Vec3 d = l.position - ref;
    float dist = glm::length(d);
    if (!(dist > 0.0f) || !std::isfinite(dist)) return std::nullopt;
    s.wi = d / dist;
    s.p = l.position;
    float f = l.distance_falloff(dist);
    if (l.kind == LightDesc::Kind::Spot) f *= l.spot_falloff(glm::dot(l.direction, -s.wi));
    if (!(f > 0.0f)) return std::nullopt;
    s.li = l.intensity * f;
    return s;
}

}  // namespace ptcr
