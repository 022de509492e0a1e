#include "renderer/lights/scene_lighting.h"

#include <chrono>
#include <cmath>

#include "renderer/materials/material.h"
#include "renderer/lights/sky.h"

namespace ptcr {

namespace {
std::string rgb_str(const Vec3& c) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", double(c.x), double(c.y), double(c.z));
    return buf;
}
float finite_or(float v, float fallback) { return std::isfinite(v) ? v : fallback; }
}  // namespace

BackgroundDesc effective_background(const SceneDesc& desc, const std::optional<Vec3>& background_override) {
    BackgroundDesc bg = desc.background;
    if (background_override) {
        bg = BackgroundDesc{};
        bg.color = *background_override;
    }
    bg.intensity = std::fmax(0.0f, finite_or(bg.intensity, 1.0f));
    return bg;
}

namespace {
SkyBake timed_sky_bake(const BackgroundDesc& bg, const SunDesc& sun) {
    const auto t0 = std::chrono::steady_clock::now();
    SkyBake b{bake_sky(bg, sun), 0.0};
    b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return b;
}

// The sky table of `previous` serves when the background and sun are as they were.
bool previous_sky_serves(const SceneLighting* previous, const BackgroundDesc& bg, const SunDesc& sun) {
    return previous && previous->env && previous->baked_background == bg && previous->baked_sun == sun &&
           previous->env_source == "sky";
}
}  // namespace

std::future<SkyBake> start_sky_bake(const SceneDesc& desc, const std::optional<Vec3>& background_override,
                                    const SceneLighting* previous) {
    const BackgroundDesc bg = effective_background(desc, background_override);
    if (bg.kind != BackgroundDesc::Kind::Sky || previous_sky_serves(previous, bg, desc.sun)) return {};
    return std::async(std::launch::async, [bg, sun = desc.sun] { return timed_sky_bake(bg, sun); });
}

SceneLighting bake_lighting(const SceneDesc& desc, const std::optional<Vec3>& background_override,
                            const Aabb& bounds, std::vector<Light>& lights, EffectSet& effects,
                            Diagnostics& diag, const SceneLighting* previous, std::future<SkyBake>* sky,
                            const Vec3d& render_origin) {
    SceneLighting lt;
    const FileLoc loc{desc.name, 0};
    if (!bounds.empty()) {
        lt.center = bounds.center();
        lt.radius = std::fmax(0.5f * glm::length(bounds.extent()), 1e-3f);
        if (!std::isfinite(lt.radius) || !is_finite(lt.center)) lt = SceneLighting{};
    }
    const double r = double(lt.radius);
    const BackgroundDesc bg = effective_background(desc, background_override);
    lt.background_kind = bg.kind;
    lt.baked_background = bg;
    lt.baked_sun = desc.sun;
    // The map or sky table of an earlier bake with the same inputs (an interactive edit of
    // something else): tables are expensive, the rest of the lighting is not.
    const bool same_inputs = previous && previous->env && previous->baked_background == bg;

    if (bg.kind == BackgroundDesc::Kind::Map) {
        const bool ok = bg.image >= 0 && size_t(bg.image) < desc.images.size();
        std::optional<EnvironmentMap> map;
        if (ok) lt.baked_image = desc.images.shared(size_t(bg.image));
        if (ok && same_inputs && previous->baked_image == lt.baked_image) map = std::nullopt;
        else if (ok) map = EnvironmentMap::from_image(desc.images[size_t(bg.image)], sanitize_color(bg.color, 1e30f) * bg.intensity,
                                                 finite_or(bg.rotation_deg, 0.0f));
        if (ok && same_inputs && previous->baked_image == lt.baked_image) {
            lt.env = previous->env;
            lt.env_source = previous->env_source;
            effects.add(Effect::EnvironmentMap);
        } else if (map) {
            lt.env = std::make_shared<const EnvironmentMap>(std::move(*map));
            lt.env_source = bg.path.empty() ? desc.images[size_t(bg.image)].name : bg.path;
            effects.add(Effect::EnvironmentMap);
        } else {
            lt.background = sanitize_color(bg.color * bg.intensity, 1e30f);
            lt.background_kind = BackgroundDesc::Kind::Constant;
            diag.warning(loc, "environment map '" + bg.path + "': no image was loaded; using a constant background " +
                                  rgb_str(lt.background));
        }
    } else if (bg.kind == BackgroundDesc::Kind::Sky) {
        if (!(bg.turbidity >= 1.0f && bg.turbidity <= 20.0f))
            diag.warning(loc, "sky turbidity " + std::to_string(bg.turbidity) + " outside [1, 20]: clamped");
        if (previous_sky_serves(previous, bg, desc.sun)) {
            lt.env = previous->env;
        } else {  // the table start_sky_bake began, else one baked here; its own time counts
            SkyBake b = sky && sky->valid() ? sky->get() : timed_sky_bake(bg, desc.sun);
            lt.env = std::make_shared<const EnvironmentMap>(std::move(b.map));
            lt.sky_bake_seconds = b.seconds;
        }
        lt.env_source = "sky";
        effects.add(Effect::Sky);
    } else {
        lt.background = sanitize_color(bg.color, 1e30f);
    }
    if (max_component(lt.background) > 0.0f) effects.add(Effect::Background);
    if (lt.env && !lt.env->black()) {
        Light l;
        l.kind = LightKind::Environment;
        l.flux = M_PI * r * r * lt.env->luminance_integral();
        lt.env_light = static_cast<int32_t>(lights.size());
        lights.push_back(l);
    }

    // The sun.
    const SunDesc& sd = desc.sun;
    if (sd.enabled) {
        Vec3 e = sanitize_color(sd.color, 1e30f) * std::fmax(0.0f, finite_or(sd.irradiance, 0.0f));
        if (!std::isfinite(sd.irradiance) || sd.irradiance < 0.0f)
            diag.warning(loc, "sun irradiance must be a non-negative number: the sun is off");
        const bool sky_sun = bg.kind == BackgroundDesc::Kind::Sky && sd.from_sky && !background_override;
        if (sky_sun) {
            const bool same = previous && previous->baked_background == bg && previous->baked_sun == sd &&
                              previous->sky_sun_irradiance.x >= 0.0f;
            lt.sky_sun_irradiance = same ? previous->sky_sun_irradiance : sanitize_color(sky_sun_irradiance(bg, sd), 1e30f);
            e = lt.sky_sun_irradiance;
        }
        Vec3 dir = sun_direction(sd);
        double diam = glm::radians(double(std::fmin(std::fmax(finite_or(sd.angular_diameter_deg, 0.0f), 0.0f), 180.0f)));
        if (!is_finite(dir) || !std::isfinite(sd.elevation_deg) || !std::isfinite(sd.azimuth_deg)) {
            diag.warning(loc, "sun elevation/azimuth are not finite: the sun is off");
        } else if (sky_sun && dir.y < 0.0f) {
            diag.info(loc, "the sun is below the horizon: only the sky lights the scene");
        } else if (max_component(e) > 0.0f) {
            lt.sun = SunLight(dir, e, diam);
            Light l;
            l.kind = LightKind::Sun;
            l.flux = M_PI * r * r * double(luminance(e));
            lt.sun_light = static_cast<int32_t>(lights.size());
            lights.push_back(l);
            effects.add(Effect::Sun);
        }
    }

    // Punctual lights.
    for (size_t i = 0; i < desc.lights.size(); ++i) {
        auto p = PunctualLight::from_desc(desc.lights[i], render_origin);
        if (!p) {
            diag.warning(loc, "light '" + desc.lights[i].name + "': non-finite or degenerate transform or " +
                                  "negative intensity, skipped");
            continue;
        }
        Light l;
        l.kind = LightKind::Punctual;
        l.index = static_cast<uint32_t>(lt.punctual.size());
        l.flux = p->power(r);
        if (!(l.flux > 0.0)) continue;
        lt.punctual.push_back(*p);
        lights.push_back(l);
        effects.add(Effect::PunctualLights);
    }
    return lt;
}

}  // namespace ptcr
