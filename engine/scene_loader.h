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
};

/// Records in every mesh of `scene` (just loaded from the model `file`) where it came from.
void tag_mesh_sources(SceneDesc& scene, const std::string& file, int gltf_scene);

/// Loads `spec`: "builtin:NAME" or a path to a scene file. Never throws, never exits.
LoadResult load_scene(const std::string& spec, const LoadOptions& options = {});

}  // namespace ptcr
