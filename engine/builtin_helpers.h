#pragma once
// Small helpers for the built-in scenes built in C++ (engine/builtin_seed_scenes.cpp; not a public API).
#include <string>

#include "engine/scene_desc.h"

namespace ptcr::builtin {

inline ObjectDesc shape_object(std::string name, ShapeKind shape, MaterialId mat, const Mat4d& transform,
                               MeshId mesh = -1) {
    ObjectDesc o;
    o.name = std::move(name);
    o.shape = shape;
    o.mesh = mesh;
    o.material = mat;
    o.transform = transform;
    return o;
}

}  // namespace ptcr::builtin
