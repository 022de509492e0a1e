#pragma once
// Scenes built into the program, addressed as "builtin:NAME" (docs/scenes.md). Most are data:
// the native JSON files in assets/scenes/, embedded in the binary at build time; the few whose
// meshes are large and procedural are C++ factories (engine/builtin_seed_scenes.cpp). Both kinds
// are registered once, in the table in engine/builtin_scenes.cpp.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/scene_desc.h"
#include "engine/scene_loader.h"

namespace ptcr {

struct BuiltinSceneInfo {
    std::string name;
    std::string description;
};

/// Every built-in scene, in the order `ptcr scenes` lists them.
const std::vector<BuiltinSceneInfo>& builtin_scenes();
/// The scene called `name` (without the "builtin:" prefix), with the diagnostics of loading it
/// (an embedded file is read by the native loader as the file "builtin:NAME"); an error naming
/// the known scenes if there is none.
LoadResult load_builtin_scene(const std::string& name);
/// The scene called `name` (without the "builtin:" prefix), or nothing if there is none.
std::optional<SceneDesc> make_builtin_scene(const std::string& name);

/// A scene file embedded from assets/scenes/: its name (the file name without ".json") and text.
struct EmbeddedSceneFile {
    std::string_view name;
    std::string_view text;
};
/// Every file in assets/scenes/ when the program was built, by name.
std::span<const EmbeddedSceneFile> embedded_scene_files();

/// Shorthands for the built-ins the tests use (each loads its assets/scenes/ file).
/// The classic Cornell box (the measured Cornell data, in metres) with its ceiling light.
SceneDesc make_cornell_box();
/// A chart of the material model: metal, plastic, glass, clearcoat and sheen by roughness.
SceneDesc make_material_chart();
/// Global fog lit by an area light through slits in a slab.
SceneDesc make_fog_shafts_scene();
/// Closed transmissive objects with scattering interiors.
SceneDesc make_murky_glass_scene();
/// A diffuse sphere of the given albedo under a uniform white environment: a furnace (the
/// "furnace" scene with that albedo; 1 and 0.5 are the built-ins "furnace" and "furnace-half").
SceneDesc make_furnace_scene(float albedo);

/// The built-ins that stay code: PTCR 2.0's demonstrations whose meshes (and normal maps) are
/// large and procedural (engine/builtin_seed_scenes.cpp).
SceneDesc make_seed_outdoor_scene();
SceneDesc make_seed_water_scene();
SceneDesc make_seed_glow_fog_scene();

}  // namespace ptcr
