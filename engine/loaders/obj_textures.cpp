// Images and textures of an OBJ's materials: files loaded once, packed images (metallic-
// roughness, colour + alpha), normal-map detection (engine/loaders/obj_internal.h).
#include <cmath>
#include <system_error>

#include "engine/image.h"
#include "engine/loaders/obj_internal.h"
#include "engine/loaders/text_util.h"

namespace ptcr::obj {

namespace fs = std::filesystem;
using text::locate_file;

namespace {

/// Linear [0,1] to the sRGB encoding (for float images used in 8-bit sRGB composites).
float linear_to_srgb(float x) {
    x = std::clamp(x, 0.0f, 1.0f);
    return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

/// Channel c of pixel (x, y), 0..255 (floats clamped, optionally sRGB-encoded).
uint8_t pixel_u8(const Image& img, int x, int y, int c, bool srgb = false) {
    const size_t i =
        (static_cast<size_t>(y) * static_cast<size_t>(img.width) + static_cast<size_t>(x)) *
            static_cast<size_t>(img.channels) +
        static_cast<size_t>(c);
    if (!img.is_float()) return i < img.u8.size() ? img.u8[i] : 0;
    float v = i < img.f32.size() ? img.f32[i] : 0.0f;
    if (!std::isfinite(v)) v = 0.0f;
    v = srgb ? linear_to_srgb(v) : std::clamp(v, 0.0f, 1.0f);
    return static_cast<uint8_t>(std::lround(v * 255.0f));
}

bool image_valid(const Image& img) {
    if (img.width <= 0 || img.height <= 0 || img.channels < 1 || img.channels > 4) return false;
    const size_t n = static_cast<size_t>(img.width) * static_cast<size_t>(img.height) *
                     static_cast<size_t>(img.channels);
    return img.is_float() ? img.f32.size() >= n : img.u8.size() >= n;
}

uint8_t scalar_at(const Image& img, int channel, int x, int y) {
    if (channel >= 0) return pixel_u8(img, x, y, channel);
    float l = 0.2126f * float(pixel_u8(img, x, y, 0)) + 0.7152f * float(pixel_u8(img, x, y, 1)) +
              0.0722f * float(pixel_u8(img, x, y, 2));
    return static_cast<uint8_t>(std::lround(l));
}

/// Packs scalar and colour maps into one 8-bit image at the largest source size (nearest).
Image pack_image(const PackRequest& req) {
    Image out;
    out.name = req.name;
    out.width = out.height = 1;
    for (const PackSource& s : req.src)
        if (s.image) {
            out.width = std::max(out.width, s.image->width);
            out.height = std::max(out.height, s.image->height);
        }
    out.channels = req.channels;
    out.u8.resize(static_cast<size_t>(out.width) * static_cast<size_t>(out.height) *
                  static_cast<size_t>(out.channels));
    size_t i = 0;
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < out.channels; ++c) {
                const PackSource& s = req.src[c];
                uint8_t v = s.constant;
                if (s.image) {
                    int sx = static_cast<int>(int64_t(x) * s.image->width / out.width);
                    int sy = static_cast<int>(int64_t(y) * s.image->height / out.height);
                    v = s.channel < 0
                            ? scalar_at(*s.image, -1, sx, sy)
                            : pixel_u8(*s.image, sx, sy, std::min(s.channel, s.image->channels - 1),
                                       s.srgb);
                }
                out.u8[i++] = v;
            }
    return out;
}

}  // namespace

int scalar_channel(const Image& img, const std::string& statement, char imfchan, bool alpha_map) {
    const bool explicit_chan = statement.find("-imfchan") != std::string::npos;
    const bool has_alpha = img.channels == 2 || img.channels == 4;
    if (explicit_chan) {
        switch (imfchan) {
            case 'r':
                return 0;
            case 'g':
                return std::min(1, img.channels - 1);
            case 'b':
                return std::min(2, img.channels - 1);
            case 'm':
                return has_alpha ? img.channels - 1 : 0;
            case 'l':
                return img.channels >= 3 ? -1 : 0;
            default:
                break;
        }
    }
    return alpha_map && has_alpha ? img.channels - 1 : 0;
}

ImageId TextureCache::image(const std::string& written, const MtlInfo& mtl, int line,
                            bool* loaded) {
    std::string path = resolve(written, mtl.file);
    auto it = images_.find(path);
    if (it != images_.end()) {
        if (loaded) *loaded = loaded_.count(it->second) > 0;
        return it->second;
    }
    std::error_code ec;
    ImageId id = -1;
    if (!fs::is_regular_file(path, ec)) {
        diag_.warning({mtl.file, line}, "texture '" + written + "' not found (looked for " +
                                            path + "); using the missing-texture placeholder");
    } else {
        ImageLoadResult r = load_image_file(path);
        if (r.image && image_valid(*r.image)) {
            r.image->name = path;
            id = scene_.add_image(std::move(*r.image));
            loaded_.insert(id);
        } else {
            diag_.warning({mtl.file, line}, "texture '" + written + "' could not be read (" +
                                                (r.error.empty() ? "invalid image" : r.error) +
                                                "); using the missing-texture placeholder");
        }
    }
    if (id < 0) id = scene_.add_image(make_missing_texture_image(path));
    images_[path] = id;
    if (loaded) *loaded = loaded_.count(id) > 0;
    return id;
}

TextureId TextureCache::texture(ImageId image, WrapMode wrap) {
    auto key = std::make_pair(image, static_cast<int>(wrap));
    auto it = textures_.find(key);
    if (it != textures_.end()) return it->second;
    TextureDesc t;
    t.name = scene_.images[static_cast<size_t>(image)].name;
    t.image = image;
    t.wrap_s = t.wrap_t = wrap;
    TextureId id = scene_.add_texture(std::move(t));
    textures_[key] = id;
    return id;
}

ImageId TextureCache::packed(const PackRequest& req) {
    auto it = composites_.find(req.name);
    if (it != composites_.end()) return it->second;
    ImageId id = scene_.add_image(pack_image(req));
    composites_[req.name] = id;
    return id;
}

void TextureCache::discard(ImageId id) {
    if (id < 0 || static_cast<size_t>(id) + 1 != scene_.images.size()) return;
    for (const auto& [key, tid] : textures_)
        if (key.first == id) return;
    for (auto it = images_.begin(); it != images_.end(); ++it)
        if (it->second == id) {
            images_.erase(it);
            break;
        }
    loaded_.erase(id);
    scene_.images.pop_back();
}

std::string TextureCache::resolve(std::string written, const std::string& mtl_file) {
    std::replace(written.begin(), written.end(), '\\', '/');
    return locate_file(fs::path(mtl_file).parent_path(), written).lexically_normal().string();
}

bool looks_like_normal_map(const Image& img) {
    if (img.channels < 3) return false;
    double r = 0.0, g = 0.0, b = 0.0, grey = 0.0;
    int n = 0;
    const int sx = std::max(1, img.width / 64), sy = std::max(1, img.height / 64);
    for (int y = 0; y < img.height; y += sy)
        for (int x = 0; x < img.width; x += sx) {
            int pr = pixel_u8(img, x, y, 0), pg = pixel_u8(img, x, y, 1),
                pb = pixel_u8(img, x, y, 2);
            r += pr;
            g += pg;
            b += pb;
            grey += (std::abs(pr - pb) < 8 && std::abs(pg - pb) < 8) ? 1.0 : 0.0;
            ++n;
        }
    if (n == 0) return false;
    r /= 255.0 * n;
    g /= 255.0 * n;
    b /= 255.0 * n;
    return b > 0.6 && r > 0.3 && r < 0.7 && g > 0.3 && g < 0.7 && grey / n < 0.5;
}

}  // namespace ptcr::obj
