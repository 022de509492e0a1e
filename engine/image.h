#pragma once
// Images as plain data, the one image type of PTCR: textures and environment maps of the scene
// description, and the renderer's float RGB output (renderer/image/image_io.h writes it). The one
// reader: PNG, JPEG, BMP, TGA, HDR through stb_image, EXR through tinyexr, and PFM. Loading
// never throws: errors come back as messages naming the file.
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
    /// A linear float RGB image (3 channels, rows top first): `rgb` holds width * height * 3
    /// values, or is empty for a black image of that size.
    static Image rgb(int width, int height, std::vector<float> rgb = {});
    /// True for a float image of 3 channels with all its values (what rgb() makes).
    bool is_rgb_float() const {
        return channels == 3 && width > 0 && height > 0 &&
               f32.size() == static_cast<size_t>(width) * static_cast<size_t>(height) * 3;
    }
};

struct ImageLoadResult {
    std::optional<Image> image;
    std::string error;  ///< set when image is empty
};

/// Refuses images above this many pixels before allocating (absurd headers, zip bombs).
inline constexpr int64_t kMaxImagePixels = int64_t(1) << 28;

/// Loads an image file; the format comes from the file's contents (EXR and PFM by their magic
/// numbers).
ImageLoadResult load_image_file(const std::string& path);
/// Loads an image file as linear float RGB (to_rgb_float), for images compared as radiance.
ImageLoadResult load_image_rgb(const std::string& path);
/// `img` as linear float RGB: floats kept, 8-bit values scaled to [0, 1] without decoding sRGB,
/// one or two channels (grey, grey + alpha) replicated to RGB, alpha dropped.
Image to_rgb_float(const Image& img);
/// Decodes an image held in memory (e.g. a glTF buffer view); `name` labels errors.
ImageLoadResult load_image_memory(const uint8_t* data, size_t size, const std::string& name);

/// The magenta and black checkerboard used in place of a missing or broken texture.
Image make_missing_texture_image(const std::string& name);

}  // namespace ptcr
