#pragma once
// PTCR 2.0 `.scn` scene import (the thesis program's text format: objects, materials, params)
// into a SceneDesc, plus its binary `.msh` triangle meshes. The format and how its values map
// to ours: docs/history.md#the-scn-format. Loading never throws and never exits; problems come
// back as diagnostics.
#include <cstdint>
#include <optional>
#include <string>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"
#include "engine/scene_loader.h"

namespace ptcr {

/// Counts above this in a `.msh` header are refused before anything is allocated.
inline constexpr uint32_t kMaxMshCount = uint32_t(1) << 26;

/// Loads a `.scn` file and the meshes (`.msh`, `.obj`) and textures it names, resolved relative
/// to the file the way PTCR 2.0 did (objects/, textures/ next to the file or one level up).
/// The scene is returned even when some lines had errors (they are listed in diagnostics);
/// it is empty only when the file cannot be read, is empty, or has no `*` section line.
LoadResult load_scn(const std::string& path);

/// Reads a PTCR 2.0 `.msh` file: uint32 nverts, uint32 nfaces, float32[3] * nverts,
/// uint32[3] * nfaces, little-endian. Checks the header against the file size and every index
/// against nverts; returns nothing (with an error in `diag`) on any problem. The mesh gets
/// area-weighted smooth vertex normals, as PTCR 2.0 computed them
/// (docs/history.md#meshes-and-the-msh-format).
std::optional<MeshDesc> load_msh(const std::string& path, Diagnostics& diag);

}  // namespace ptcr
