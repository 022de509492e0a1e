#pragma once
// Lighting that is not scene geometry, baked from a SceneDesc: the background (constant,
// environment map or analytic sky), the sun and the punctual lights. Each sampled one is
// appended to the render scene's light list so that one LightSampler chooses among all
// lights by power. Power estimates of distant lights follow pbrt: pi r^2 times the radiance
// integrated over directions (environment) or the irradiance (sun, directional), with r the
// radius of the scene's bounding sphere.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"
#include "renderer/geometry/aabb.h"
#include "renderer/scene/effects.h"
#include "renderer/lights/environment.h"
#include "renderer/lights/lights.h"
#include "renderer/lights/punctual.h"
#include "renderer/lights/sun.h"

namespace ptcr {

struct SceneLighting {
    Vec3 background{0.0f};  ///< constant radiance of escaping rays (reached by BSDF sampling only)
    std::shared_ptr<const EnvironmentMap> env;  ///< environment map or baked sky, if any
    BackgroundDesc::Kind background_kind = BackgroundDesc::Kind::Constant;
    std::string env_source;                      ///< map file, or "sky"
    std::optional<SunLight> sun;
    std::vector<PunctualLight> punctual;
    int32_t env_light = -1, sun_light = -1;      ///< indices into the light list, -1 = none
    Vec3 center{0.0f};
    float radius = 1.0f;                         ///< bounding sphere of the scene
    double sky_bake_seconds = 0.0;
    // What `env` was baked from: a later bake with the same inputs shares it.
    BackgroundDesc baked_background;
    SunDesc baked_sun;
    std::shared_ptr<const Image> baked_image;
    Vec3 sky_sun_irradiance{-1.0f};  ///< the sky model's sun (costly to integrate), if computed

    /// Distance from `p` to a point certainly beyond the scene (shadow rays to distant lights).
    float far_distance(const Vec3& p) const { return 2.0f * (glm::length(p - center) + radius) + 1.0f; }
};

/// Bakes the lighting of `desc` for a scene with geometry `bounds`. `background_override`
/// replaces the background by that constant radiance. Appends lights to `lights`.
SceneLighting bake_lighting(const SceneDesc& desc, const std::optional<Vec3>& background_override,
                            const Aabb& bounds, std::vector<Light>& lights, EffectSet& effects,
                            Diagnostics& diag, const SceneLighting* previous = nullptr);

}  // namespace ptcr
