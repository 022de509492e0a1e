#pragma once
// Decoded images as plain data, and loading them from files or memory (PNG, JPEG, BMP, TGA, HDR
// through stb_image; EXR through tinyexr). Loading never throws: errors come back as messages.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ptcr {

/// Pixels of one image, row 0 at the top, `channels` interleaved values per pixel (1 to 4).
/// 8-bit images keep their encoded bytes (sRGB or linear is decided by the texture slot that
/// uses them); HDR and EXR images are linear floats.
struct Image {
    std::string name;  ///< file path, or a description such as "model.glb: image 3"
    int width = 0, height = 0, channels = 0;
    std::vector<uint8_t> u8;   ///< width * height * channels bytes, or empty
    std::vector<float> f32;    ///< width * height * channels floats, or empty
    bool is_float() const { return !f32.empty(); }
};

struct ImageLoadResult {
    std::optional<Image> image;
    std::string error;  ///< set when image is empty
};

/// Refuses images above this many pixels before allocating (absurd headers, zip bombs).
inline constexpr int64_t kMaxImagePixels = int64_t(1) << 28;

/// Loads an image file; the format comes from the file's contents (EXR by its magic number).
ImageLoadResult load_image_file(const std::string& path);
/// Decodes an image held in memory (e.g. a glTF buffer view); `name` labels errors.
ImageLoadResult load_image_memory(const uint8_t* data, size_t size, const std::string& name);

/// The magenta and black checkerboard used in place of a missing or broken texture.
Image make_missing_texture_image(const std::string& name);

}  // namespace ptcr
