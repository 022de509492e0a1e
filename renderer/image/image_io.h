#pragma once
// Writing images: the renderer's float RGB output (Image::rgb, engine/image.h) to PNG, EXR or
// PFM. PNG is display-referred: exposed, tone mapped, sRGB, 8-bit, dithered. EXR and PFM hold
// the linear float radiance untouched. Reading goes through the one reader, load_image_file
// or load_image_rgb (engine/image.h).
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/image.h"
#include "renderer/image/tonemap.h"

namespace ptcr {

struct DisplaySettings {
    float exposure_ev = 0.0f;
    ToneMap tonemap = ToneMap::PbrNeutral;
    bool dither = true;
};

enum class ImageFormat { Png, Exr, Pfm };
/// The format implied by the file extension (case-insensitive), if it is one we write.
std::optional<ImageFormat> image_format_for(const std::string& path);

/// Writes `img` (a float RGB image: Image::is_rgb_float) to `path` (format from the extension)
/// through a temporary file and a rename. Returns an error message on failure.
Failure write_image(const std::string& path, const Image& img,
                                       const DisplaySettings& display = {});

/// 8-bit sRGB bytes (RGB) of the display transform, as written to PNG.
std::vector<unsigned char> to_srgb8(const Image& img, const DisplaySettings& display);

}  // namespace ptcr
