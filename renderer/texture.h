#pragma once
// Baked textures: sampling images (bilinear or nearest, wrap modes, sRGB or linear decoding
// per slot) and procedural patterns, in linear RGBA.
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"

namespace ptcr {

/// Applies KHR_texture_transform: T(offset) * R(rotation) * S(scale) * uv.
Vec2 apply_texture_transform(const TextureTransform& t, Vec2 uv);

class TextureStore {
public:
    TextureStore() = default;
    /// Takes the scene's images and textures. A texture whose image is missing, empty or out of
    /// range samples a magenta checker instead, with a warning in `diag` naming it.
    TextureStore(const std::vector<Image>& images, const std::vector<TextureDesc>& textures,
                 Diagnostics& diag);

    size_t size() const { return textures_.size(); }
    /// RGBA at `uv` (UVs already transformed; origin top-left, v downwards), linear. `srgb`
    /// decodes 8-bit RGB with the sRGB curve (alpha is always linear); float images are linear
    /// either way. Filtering happens after decoding. An invalid id returns (1,1,1,1).
    Vec4 eval(TextureId id, Vec2 uv, bool srgb) const;
    /// Convenience: the slot's texture at the slot's UV set, with its transform.
    Vec4 eval(const TextureSlot& slot, const Vec2 uv_sets[2], bool srgb) const;

private:
    struct Baked;  // defined in texture.cpp
    std::vector<Image> images_;
    std::vector<TextureDesc> textures_;
};

}  // namespace ptcr
