#pragma once
// Saving what the viewer shows: the window's framebuffer (panels included) as PNG, and the
// render itself as a tone-mapped PNG plus the linear EXR, named by date, time and spp.
#include <optional>
#include <string>

#include "engine/diagnostics.h"
#include "renderer/session/film.h"
#include "renderer/image/image_io.h"

namespace ptcr::ui {

/// Reads the current GL framebuffer (width x height) and writes it to `path` as PNG.
Failure save_framebuffer_png(const std::string& path, int width, int height);

/// "ptcr-YYYYMMDD-HHMMSS-<spp>spp" (no extension), in local time.
std::string screenshot_basename(uint64_t spp);

/// Writes DIR/BASE.png (display transform) and DIR/BASE.exr (linear). Returns the error of the
/// first failure, or nothing; `written` receives the paths.
Failure save_render(const FilmSnapshot& film, const DisplaySettings& display,
                                       const std::string& dir, std::string* written);

}  // namespace ptcr::ui
