#pragma once
// Writing (and, for tests and tools, reading) images. PNG is display-referred: exposed, tone
// mapped, sRGB, 8-bit, dithered. EXR and PFM hold the linear float radiance untouched.
#include <optional>
#include <string>
#include <vector>

#include "renderer/image/tonemap.h"

namespace ptcr {

struct DisplaySettings {
    float exposure_ev = 0.0f;
    ToneMap tonemap = ToneMap::PbrNeutral;
    bool dither = true;
};

/// A float RGB image, top row first.
struct ImageRgbF {
    int width = 0, height = 0;
    std::vector<float> rgb;
};

enum class ImageFormat { Png, Exr, Pfm };
/// The format implied by the file extension (case-insensitive), if it is one we write.
std::optional<ImageFormat> image_format_for(const std::string& path);

/// Writes `img` to `path` (format from the extension) through a temporary file and a rename.
/// Returns an error message on failure.
std::optional<std::string> write_image(const std::string& path, const ImageRgbF& img,
                                       const DisplaySettings& display = {});

/// 8-bit sRGB bytes (RGB) of the display transform, as written to PNG.
std::vector<unsigned char> to_srgb8(const ImageRgbF& img, const DisplaySettings& display);

/// Reads a PFM (colour "PF" or grey "Pf", either byte order) into top-row-first RGB.
std::optional<ImageRgbF> read_pfm(const std::string& path, std::string* error = nullptr);
/// Reads an EXR's RGB channels.
std::optional<ImageRgbF> read_exr(const std::string& path, std::string* error = nullptr);

}  // namespace ptcr
