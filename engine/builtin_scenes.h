#pragma once
// Scenes built into the program, addressed as "builtin:NAME".
#include <optional>
#include <string>
#include <vector>

#include "engine/scene_desc.h"

namespace ptcr {

struct BuiltinSceneInfo {
    std::string name;
    std::string description;
};

/// Every built-in scene, in the order `ptcr scenes` lists them.
const std::vector<BuiltinSceneInfo>& builtin_scenes();
/// The scene called `name` (without the "builtin:" prefix), or nothing if there is none.
std::optional<SceneDesc> make_builtin_scene(const std::string& name);

/// The classic Cornell box (the measured Cornell data, in metres) with its ceiling light.
SceneDesc make_cornell_box();
/// A chart of the material model: metal, plastic, glass, clearcoat and sheen by roughness.
SceneDesc make_material_chart();
/// Global fog lit by an area light through slits in a slab (engine/builtin_media_scenes.cpp).
SceneDesc make_fog_shafts_scene();
/// Closed transmissive objects with scattering interiors (engine/builtin_media_scenes.cpp).
SceneDesc make_murky_glass_scene();
/// PTCR 2.0's eight demonstrations (engine/builtin_seed_scenes.cpp).
SceneDesc make_seed_outdoor_scene();
SceneDesc make_seed_sun_slit_scene();
SceneDesc make_seed_sphere_chart_scene();
SceneDesc make_seed_water_scene();
SceneDesc make_seed_cornell_spheres_scene();
SceneDesc make_seed_nested_scene();
SceneDesc make_seed_glow_fog_scene();
SceneDesc make_seed_rgb_shafts_scene();
/// A diffuse sphere of the given albedo under a uniform white environment: a furnace.
SceneDesc make_furnace_scene(float albedo);

}  // namespace ptcr
