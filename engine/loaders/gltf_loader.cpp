// glTF 2.0 import (stub until implemented).
#include "engine/loaders/gltf_loader.h"

namespace ptcr {

LoadResult load_gltf(const std::string& path, const GltfOptions&) {
    LoadResult r;
    r.diagnostics.error({path, 0}, "glTF import is not implemented yet");
    return r;
}

}  // namespace ptcr
