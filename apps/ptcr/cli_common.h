#pragma once
// Shared pieces of the ptcr subcommands: loading a scene spec, printing diagnostics, choosing
// a camera and the image size.
#include <optional>
#include <string>

#include "engine/scene_desc.h"
#include "engine/scene_loader.h"

namespace ptcr::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< bad scene, I/O failure
inline constexpr int kExitUsage = 2;    ///< bad command line

/// Prints warnings (and errors) of a load to stderr; returns true if there was an error.
bool report(const Diagnostics& d, bool quiet);

/// Loads the scene spec; on failure prints "error: FILE[:LINE]: message" and returns nothing.
std::optional<SceneDesc> load_or_report(const std::string& spec, bool quiet,
                                        const LoadOptions& options = {});

/// The camera `which` names (a name, or an index), the first camera when `which` is empty, or
/// a camera framing the scene bounds when the scene has none. Empty on an unknown camera, with
/// `error` set.
std::optional<CameraDesc> choose_camera(const SceneDesc& scene, const std::string& which,
                                        const Vec3d& bounds_lo, const Vec3d& bounds_hi,
                                        std::string* error);

/// Parses "R,G,B" (or one value for grey): finite, non-negative numbers.
std::optional<Vec3> parse_rgb(const std::string& s);

}  // namespace ptcr::cli
