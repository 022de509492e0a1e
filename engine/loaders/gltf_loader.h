#pragma once
#include <cstdint>
// glTF 2.0 import (.gltf with external or embedded buffers, .glb) into a SceneDesc.
#include <string>

#include "engine/scene_loader.h"

namespace ptcr {

struct GltfOptions {
    int scene = -1;  ///< which glTF scene; -1 = the file's default scene (or scene 0)
    /// Bytes the decoded meshes may take (0: the memory available, engine/memory_budget.h).
    uint64_t memory_budget = 0;
};

/// Loads `path`. Errors and warnings name the file and, where known, the JSON path or byte
/// offset. Never throws.
LoadResult load_gltf(const std::string& path, const GltfOptions& options = {});

}  // namespace ptcr
