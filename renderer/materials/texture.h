#pragma once
// Baked textures: sampling images (bilinear or nearest, wrap modes, sRGB or linear decoding
// per slot) and procedural patterns, in linear RGBA.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"

namespace ptcr {

/// Applies KHR_texture_transform: T(offset) * R(rotation) * S(scale) * uv, with
/// R = [cos sin; -sin cos] (rows), so u' = cos u + sin v, v' = -sin u + cos v before the offset.
Vec2 apply_texture_transform(const TextureTransform& t, Vec2 uv);

class TextureStore {
public:
    TextureStore() = default;
    /// Takes the scene's images and textures. A texture whose image is missing, empty or out of
    /// range samples a magenta checker instead, with a warning in `diag` naming it.
    TextureStore(const CowList<Image>& images, const std::vector<TextureDesc>& textures,
                 Diagnostics& diag);

    size_t size() const { return textures_.size(); }
    /// RGBA at `uv` (UVs already transformed; origin top-left, v downwards), linear. `srgb`
    /// decodes 8-bit RGB with the sRGB curve (alpha is always linear); float images are linear
    /// either way. Filtering happens after decoding. An invalid id returns (1,1,1,1); a
    /// non-finite coordinate is treated as 0. Texel (i, j) has its centre at
    /// ((i + 0.5) / width, (j + 0.5) / height). Thread-safe: eval only reads.
    Vec4 eval(TextureId id, Vec2 uv, bool srgb) const;
    /// Convenience: the slot's texture at the slot's UV set, with its transform.
    Vec4 eval(const TextureSlot& slot, const Vec2 uv_sets[2], bool srgb) const;

private:
    /// Per texture, everything eval needs, resolved and validated once.
    struct Baked {
        enum class Format : uint8_t { Checker, U8, F32 };
        Format format = Format::Checker;
        int image = -1;  ///< index into images_ (U8, F32)
        int width = 0, height = 0, channels = 0;
        float fwidth = 0.0f, fheight = 0.0f;
        WrapMode wrap_s = WrapMode::Repeat, wrap_t = WrapMode::Repeat;
        FilterMode filter = FilterMode::Linear;
        Vec3 checker_a{0.0f}, checker_b{0.0f};
        float checker_scale = 0.0f;
    };
    CowList<Image> images_;  ///< the scene's images (shared, not copied), then any placeholders
    std::vector<TextureDesc> textures_;
    std::vector<Baked> baked_;   ///< one per texture
    /// Byte to value: v / 255, and the sRGB electro-optical curve of v / 255.
    std::array<float, 256> linear_lut_{}, srgb_lut_{};
};

/// A scene's textures as baked, with what they were baked from: a later bake whose images
/// (CowList identity) and texture descriptions are unchanged shares the store.
struct BakedTextures {
    std::shared_ptr<const TextureStore> store;
    std::vector<std::shared_ptr<const Image>> images;
    std::vector<TextureDesc> descs;
    Diagnostics diag;  ///< the store's warnings (reported again by every bake that shares it)
};
BakedTextures bake_textures(const SceneDesc& desc, const BakedTextures* reuse);

}  // namespace ptcr
