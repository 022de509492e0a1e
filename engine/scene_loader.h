#pragma once
// Entry point for loading a scene from "builtin:NAME" or a file path.
#include <optional>
#include <string>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"

namespace ptcr {

struct LoadResult {
    std::optional<SceneDesc> scene;  ///< empty when loading failed
    Diagnostics diagnostics;         ///< errors (when failed), warnings and notes
};

struct LoadOptions {
    int gltf_scene = -1;  ///< glTF: which of the file's scenes; -1 = its default scene
    /// glTF: bytes the decoded meshes may take (0: the memory available; engine/memory_budget.h).
    uint64_t memory_budget = 0;
};

/// The lighting given to a model file without any light (docs/import.md): the analytic daylight
/// sky and its sun, from the front left and above of the default view.
void set_default_model_lighting(SceneDesc& scene);
/// True when the scene's background and sun are exactly that default: a user who sets another
/// environment (an environment map, --env, --background) replaces the sun with the sky.
bool has_default_model_lighting(const SceneDesc& scene);

/// Records in every mesh of `scene` (just loaded from the model `file`) where it came from.
void tag_mesh_sources(SceneDesc& scene, const std::string& file, int gltf_scene);

/// Loads `spec`: "builtin:NAME" or a path to a scene file. Never throws, never exits.
LoadResult load_scene(const std::string& spec, const LoadOptions& options = {});

}  // namespace ptcr
