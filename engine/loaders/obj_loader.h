#pragma once
#include <cstdint>
// Wavefront OBJ + MTL import (tinyobjloader) into a SceneDesc.
#include <string>

#include "engine/scene_loader.h"

namespace ptcr {

/// Loads `path` and the MTL files it references. Never throws.
/// `memory_budget`: bytes the decoded file may take (0: the memory available, engine/memory_budget.h).
LoadResult load_obj(const std::string& path, uint64_t memory_budget = 0);

}  // namespace ptcr
