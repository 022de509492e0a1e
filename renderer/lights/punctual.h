#pragma once
// Punctual lights (KHR_lights_punctual): point and spot lights of intensity I (candela, taken
// as radiant intensity in the scene's units) giving irradiance I cos / d^2, and directional
// lights of irradiance E (lux, likewise). All are deltas: sampled by next-event estimation
// only, never hit by rays. Spot cones fall off smoothly between the outer and inner angle with
// the KHR formula; a non-zero `range` windows the inverse-square law as the glTF Sample Viewer
// does: max(0, min(1, 1 - (d / range)^4)) / d^2.
#include <optional>

#include "engine/math.h"
#include "engine/scene_desc.h"
#include "renderer/lights/sun.h"

namespace ptcr {

struct PunctualLight {
    LightDesc::Kind kind = LightDesc::Kind::Point;
    Vec3 position{0.0f};
    Vec3 direction{0.0f, 0.0f, -1.0f};  ///< where the light points (spot, directional)
    Vec3 intensity{0.0f};               ///< colour x intensity
    float range = 0.0f;                 ///< 0 = infinite
    float cos_inner = 1.0f, cos_outer = 0.0f;
    float angle_scale = 1.0f, angle_offset = 0.0f;  ///< KHR spot terms

    /// Bakes a LightDesc; nothing for a degenerate transform or non-finite values.
    /// The light of `d`, placed at its world position minus `render_origin`.
    static std::optional<PunctualLight> from_desc(const LightDesc& d, const Vec3d& render_origin = Vec3d(0.0));
    /// KHR_lights_punctual angular attenuation for the cosine between the spot axis and the
    /// direction from the light to the point: saturate(cd * scale + offset)^2.
    float spot_falloff(float cd) const;
    /// Distance attenuation at distance d (1 / d^2, windowed by range).
    float distance_falloff(float d) const;
    /// Power estimate (luminance), for light selection.
    double power(double scene_radius) const;
};

struct PunctualSample {
    Vec3 wi;          ///< unit direction from the reference point towards the light
    Vec3 li;          ///< incident irradiance (normal to wi) from the light
    Vec3 p;           ///< light position (distant: a point beyond the scene)
};

/// The light as seen from `ref`. `far_distance` places directional lights' shadow-ray ends.
std::optional<PunctualSample> sample_punctual(const PunctualLight& l, const Vec3& ref, float far_distance);

}  // namespace ptcr
