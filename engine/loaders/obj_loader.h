#pragma once
// Wavefront OBJ + MTL import (tinyobjloader) into a SceneDesc.
#include <string>

#include "engine/scene_loader.h"

namespace ptcr {

/// Loads `path` and the MTL files it references. Never throws.
LoadResult load_obj(const std::string& path);

}  // namespace ptcr
