// `ptcr render` options that change a scene's lighting: --env, --sky and the sun.
#include <cmath>

#include "cli_common.h"
#include "commands.h"
#include "engine/background.h"
#include "engine/scene_loader.h"

namespace ptcr::cli {

void add_light_options(CLI::App* cmd, RenderOptions& o) {
    cmd->add_option("--env", o.env, "Equirectangular environment map (.hdr, .exr) as the background");
    cmd->add_option("--env-intensity", o.env_intensity, "Radiance scale of --env or --sky (default 1)");
    cmd->add_option("--env-rotation", o.env_rotation, "Rotation of --env about +Y in degrees");
    cmd->add_flag("--sky", o.sky, "Analytic daylight sky with its sun as the background");
    cmd->add_option("--sun-elevation", o.sun_elevation, "Sun elevation in degrees (turns the sun on)");
    cmd->add_option("--sun-azimuth", o.sun_azimuth, "Sun azimuth in degrees from +Z towards +X (turns the sun on)");
    cmd->add_option("--turbidity", o.turbidity, "Sky turbidity, 1 (clear) to 20 (hazy); default 3");
}

Failure check_light_options(const RenderOptions& o) {
    auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
    if (!o.env.empty() && o.sky) return "--env and --sky are exclusive";
    if (o.env_intensity && bad(*o.env_intensity, 0, 1e9)) return "--env-intensity must be a non-negative number";
    if (o.env_rotation && bad(*o.env_rotation, -1e6, 1e6)) return "--env-rotation must be a number of degrees";
    if (o.sun_elevation && bad(*o.sun_elevation, -90, 90)) return "--sun-elevation must be between -90 and 90";
    if (o.sun_azimuth && bad(*o.sun_azimuth, -1e6, 1e6)) return "--sun-azimuth must be a number of degrees";
    if (o.turbidity && bad(*o.turbidity, 1, 20)) return "--turbidity must be between 1 and 20";
    return std::nullopt;
}

void apply_light_options(SceneDesc& s, const RenderOptions& o, Diagnostics& diag) {
    BackgroundDesc& bg = s.background;
    // A model without lights got the default daylight (a sky at 3x with its sun). --env, --sky
    // and --background replace it: at intensity 1 unless --env-intensity says otherwise, and
    // without the default sun (--sky and the --sun-* options turn a sun on again below).
    if ((o.sky || !o.env.empty() || !o.background.empty()) && has_default_model_lighting(s)) {
        bg.intensity = 1.0f;
        s.sun.enabled = false;
    }
    if (o.sky) {
        bg.kind = BackgroundDesc::Kind::Sky;
        bg.color = Vec3(1.0f);
        s.sun.enabled = true;
        s.sun.from_sky = true;
    }
    if (o.env_intensity) bg.intensity = static_cast<float>(*o.env_intensity);
    if (o.env_rotation) bg.rotation_deg = static_cast<float>(*o.env_rotation);
    if (o.turbidity) bg.turbidity = static_cast<float>(*o.turbidity);
    if (o.sun_elevation || o.sun_azimuth) s.sun.enabled = true;
    if (o.sun_elevation) s.sun.elevation_deg = static_cast<float>(*o.sun_elevation);
    if (o.sun_azimuth) s.sun.azimuth_deg = static_cast<float>(*o.sun_azimuth);
    if (!o.env.empty()) {
        bg.color = Vec3(1.0f);
        set_background_map(s, o.env, diag, {"--env", 0});
    }
}

}  // namespace ptcr::cli
