#pragma once
// The texture slots of a MaterialDesc as a table, so that code touching "every slot" (import
// remapping, the material panel, validation) cannot forget one.
#include <array>

#include "engine/scene_desc.h"

namespace ptcr {

struct TextureSlotInfo {
    const char* label;               ///< user-facing name, e.g. "Base colour"
    TextureSlot MaterialDesc::*member;
    const char* channels;            ///< which channels are used, e.g. "RGB (sRGB)"
};

inline constexpr std::array<TextureSlotInfo, 14> kTextureSlots{{
    {"Base colour", &MaterialDesc::base_color_texture, "RGBA (sRGB)"},
    {"Metallic/roughness", &MaterialDesc::metallic_roughness_texture, "G roughness, B metallic"},
    {"Normal", &MaterialDesc::normal_texture, "RGB tangent space"},
    {"Occlusion", &MaterialDesc::occlusion_texture, "R (export only)"},
    {"Emission", &MaterialDesc::emissive_texture, "RGB (sRGB)"},
    {"Specular", &MaterialDesc::specular_texture, "A"},
    {"Specular colour", &MaterialDesc::specular_color_texture, "RGB (sRGB)"},
    {"Transmission", &MaterialDesc::transmission_texture, "R"},
    {"Thickness", &MaterialDesc::thickness_texture, "G"},
    {"Clearcoat", &MaterialDesc::clearcoat_texture, "R"},
    {"Clearcoat roughness", &MaterialDesc::clearcoat_roughness_texture, "G"},
    {"Clearcoat normal", &MaterialDesc::clearcoat_normal_texture, "RGB tangent space"},
    {"Sheen colour", &MaterialDesc::sheen_color_texture, "RGB (sRGB)"},
    {"Sheen roughness", &MaterialDesc::sheen_roughness_texture, "A"},
}};

/// Calls f(info, slot) for every texture slot of `m`.
template <class M, class F>
void for_each_texture_slot(M& m, F&& f) {
    for (const TextureSlotInfo& info : kTextureSlots) f(info, m.*(info.member));
}

}  // namespace ptcr
