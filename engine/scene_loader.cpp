#include "engine/scene_loader.h"

#include <filesystem>
#include <system_error>

#include <algorithm>
#include <cctype>

#include "engine/builtin_scenes.h"
#include "engine/loaders/gltf_loader.h"
#include "engine/loaders/native_scene.h"
#include "engine/loaders/obj_loader.h"
#include "engine/loaders/scn_loader.h"

namespace ptcr {

namespace {
constexpr std::string_view kBuiltinPrefix = "builtin:";

// Model files often come without any light. A uniform environment would be a furnace: a white
// model vanishes into it and smooth dielectrics and metals reflect nothing but a flat colour.
// They are shown in daylight instead: the analytic sky (a blue zenith, a bright horizon, a grey
// ground below it) and its sun from the front left and above of the default view (which looks
// along -Z), so shading, shadows and reflections read (docs/import.md).
// `emitters_light`: untextured emitters count as light sources (OBJ, .scn: the Cornell box's
// lamp); in glTF, whose lights are KHR_lights_punctual, emission is a glow on a lit model.
void add_default_lighting(SceneDesc& s, Diagnostics& d, const std::string& spec, bool emitters_light) {
    bool lit = !s.lights.empty() || max_component(s.background.color) > 0.0f || s.sun.enabled ||
               s.background.kind != BackgroundDesc::Kind::Constant;
    // Emissive textures (glowing details) are never light sources.
    for (const MaterialDesc& m : s.materials)
        lit = lit || (emitters_light && max_component(m.emission) > 0.0f && !m.emissive_texture.present());
    if (lit) return;
    set_default_model_lighting(s);
    d.info({spec, 0}, "the scene has no lights: using a daylight sky and sun (--background replaces the sky with a constant colour)");
}
}  // namespace

void set_default_model_lighting(SceneDesc& s) {
    s.background = BackgroundDesc{};
    s.background.kind = BackgroundDesc::Kind::Sky;
    s.background.color = Vec3(1.0f);
    // Three times the physical sky against its sun: a soft fill, as in a studio, that lifts the
    // shadows and gives glossy surfaces something bright to reflect.
    s.background.intensity = 3.0f;
    s.sun = SunDesc{};
    s.sun.enabled = true;
    s.sun.from_sky = true;
    s.sun.elevation_deg = 40.0f;
    s.sun.azimuth_deg = -35.0f;  // from +Z towards -X: the default view's front left
}

bool has_default_model_lighting(const SceneDesc& s) {
    SceneDesc d;
    set_default_model_lighting(d);
    const BackgroundDesc &a = s.background, &b = d.background;
    const SunDesc &u = s.sun, &v = d.sun;
    return a.kind == b.kind && a.color == b.color && a.intensity == b.intensity && a.rotation_deg == b.rotation_deg &&
           a.turbidity == b.turbidity && a.ground_albedo == b.ground_albedo && u.enabled == v.enabled &&
           u.elevation_deg == v.elevation_deg && u.azimuth_deg == v.azimuth_deg &&
           u.angular_diameter_deg == v.angular_diameter_deg && u.color == v.color && u.irradiance == v.irradiance &&
           u.from_sky == v.from_sky;
}

void tag_mesh_sources(SceneDesc& scene, const std::string& file, int gltf_scene) {
    std::error_code ec;
    std::string abs = std::filesystem::absolute(std::filesystem::path(file), ec).lexically_normal().string();
    if (ec) abs = file;
    for (size_t i = 0; i < scene.meshes.size(); ++i)
        scene.meshes.edit(i).source = {abs, gltf_scene, static_cast<int>(i)};
}

LoadResult load_scene(const std::string& spec, const LoadOptions& options) {
    LoadResult r;
    if (spec.rfind(kBuiltinPrefix, 0) == 0) return load_builtin_scene(spec.substr(kBuiltinPrefix.size()));
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path path(spec);
    if (!fs::exists(path, ec)) {
        r.diagnostics.error({spec, 0}, "no such file");
        return r;
    }
    if (fs::is_directory(path, ec)) {
        r.diagnostics.error({spec, 0}, "is a directory, not a scene file");
        return r;
    }
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".gltf" || ext == ".glb" || ext == ".obj") {
        GltfOptions gopt;
        gopt.scene = options.gltf_scene;
        gopt.memory_budget = options.memory_budget;
        r = (ext == ".obj") ? load_obj(spec, options.memory_budget) : load_gltf(spec, gopt);
        if (r.scene) tag_mesh_sources(*r.scene, spec, ext == ".obj" ? -1 : options.gltf_scene);
        if (r.scene) add_default_lighting(*r.scene, r.diagnostics, spec, ext == ".obj");
        return r;
    }
    if (ext == ".scn") {  // PTCR 2.0 scenes
        r = load_scn(spec);
        if (r.scene) add_default_lighting(*r.scene, r.diagnostics, spec, true);
        return r;
    }
    // The native format stores its own background: no default lighting is added.
    if (ext == ".json") return load_native_scene(spec);
    r.diagnostics.error({spec, 0},
                        "unsupported scene format '" + ext +
                            "' (supported: .json (PTCR scene), .gltf, .glb, .obj, .scn (PTCR 2.0), builtin:NAME)");
    return r;
}

}  // namespace ptcr
