#pragma once
// Setting a scene's background to an environment map file (used by the native scene loader
// and `ptcr render --env`).
#include <string>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"

namespace ptcr {

/// Loads the equirectangular image at `path` (.hdr, .exr, or 8-bit formats taken as sRGB) and
/// makes it the background (kind Map; `intensity`, tint and rotation are left as they are).
/// On failure warns at `loc` with the path and falls back to a constant background of the
/// tint x intensity. Returns whether the map was loaded.
bool set_background_map(SceneDesc& s, const std::string& path, Diagnostics& diag, const FileLoc& loc);

}  // namespace ptcr
