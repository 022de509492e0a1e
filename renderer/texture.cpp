// Texture sampling (stub until implemented).
#include "renderer/texture.h"

namespace ptcr {

Vec2 apply_texture_transform(const TextureTransform&, Vec2 uv) { return uv; }
TextureStore::TextureStore(const std::vector<Image>& images, const std::vector<TextureDesc>& textures, Diagnostics&)
    : images_(images), textures_(textures) {}
Vec4 TextureStore::eval(TextureId, Vec2, bool) const { return Vec4(1.0f); }
Vec4 TextureStore::eval(const TextureSlot& slot, const Vec2 uv_sets[2], bool srgb) const {
    if (!slot.present()) return Vec4(1.0f);
    Vec2 uv = apply_texture_transform(slot.transform, uv_sets[slot.texcoord == 1 ? 1 : 0]);
    return eval(slot.texture, uv, srgb);
}

}  // namespace ptcr
