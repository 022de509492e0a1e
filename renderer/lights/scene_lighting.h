#pragma once
// Lighting that is not scene geometry, baked from a SceneDesc: the background (constant,
// environment map or analytic sky), the sun and the punctual lights. Each sampled one is
// appended to the render scene's light list so that one LightSampler chooses among all
// lights by power. Power estimates of distant lights follow pbrt: pi r^2 times the radiance
// integrated over directions (environment) or the irradiance (sun, directional), with r the
// radius of the scene's bounding sphere.
#include <future>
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

/// The background the lighting is baked from: the scene's, or a constant one for
/// `background_override`, with a finite non-negative intensity.
BackgroundDesc effective_background(const SceneDesc& desc, const std::optional<Vec3>& background_override);

/// A sky table baked off the caller's thread, and how long that took.
struct SkyBake {
    EnvironmentMap map;
    double seconds = 0.0;
};
/// Starts baking the sky table on its own thread when bake_lighting will need a new one (the
/// background is a sky that `previous` does not already hold), so that it runs while the
/// geometry is built; an empty future otherwise.
std::future<SkyBake> start_sky_bake(const SceneDesc& desc, const std::optional<Vec3>& background_override,
                                    const SceneLighting* previous);

/// Bakes the lighting of `desc` for a scene with geometry `bounds`. `background_override`
/// replaces the background by that constant radiance. Appends lights to `lights`. `sky`: the
/// table start_sky_bake began for the same arguments (waited for here), if any. Punctual lights
/// are placed in render space, `world - render_origin` (renderer/scene/render_origin.h).
SceneLighting bake_lighting(const SceneDesc& desc, const std::optional<Vec3>& background_override,
                            const Aabb& bounds, std::vector<Light>& lights, EffectSet& effects,
                            Diagnostics& diag, const SceneLighting* previous = nullptr,
                            std::future<SkyBake>* sky = nullptr, const Vec3d& render_origin = Vec3d(0.0));

}  // namespace ptcr
