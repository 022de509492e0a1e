#pragma once
// PTCR's native scene file: readable JSON (".ptcr.json" or ".json", version key "ptcr": 1)
// holding a whole editable SceneDesc. The format is described in docs/scene-format.md.
#include <optional>
#include <string>

#include "engine/scene_loader.h"

namespace ptcr {

/// Loads a native scene file. Malformed JSON, wrong types, non-finite or out-of-range
/// numbers and bad indices are errors naming the file and line; unknown keys and unreadable
/// images are warnings (an unreadable image becomes the missing-texture checkerboard). Model
/// files referenced from `meshes` are imported (glTF, OBJ) relative to the JSON file's folder.
/// Never throws.
LoadResult load_native_scene(const std::string& path);

/// Loads a native scene from `text` (the contents of a file): as load_native_scene, with
/// `file` naming it in diagnostics (e.g. "builtin:cornell" for an embedded scene) and model
/// and image files resolved relative to the folder `dir`. Never throws.
LoadResult load_native_scene_text(const std::string& text, const std::string& file,
                                  const std::string& dir);

/// Writes `scene` to `path` atomically (a temporary file renamed over the target, so a failure
/// leaves an existing file untouched). Images whose name is an existing file are stored as
/// paths relative to the saved file; other 8-bit images are embedded as base64 PNG data URIs;
/// float images without a file are stored as "missing" (with a note in `warnings`, if given).
/// Everything else is stored inline. Returns an error message on failure, nothing on success.
/// Never throws.
Failure save_native_scene(const SceneDesc& scene, const std::string& path,
                                             std::string* warnings = nullptr);

}  // namespace ptcr
