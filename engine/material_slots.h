#pragma once
// The texture slots of a MaterialDesc as one table, so that code touching "every slot" (baking
// and validation in renderer/materials/material_eval.cpp, the native format's reader and
// writer, import remapping, the material panel) cannot forget one. A new slot is added here and
// in MaterialDesc (engine/scene_desc.h), and nowhere else.
#include <array>

#include "engine/scene_desc.h"

namespace ptcr {

struct TextureSlotInfo {
    const char* label;               ///< user-facing name, e.g. "Base colour"
    TextureSlot MaterialDesc::*member;
    const char* channels;            ///< which channels are used, e.g. "RGB (sRGB)"
    const char* key;                 ///< the key in native scene files, e.g. "base_color_texture"
};

inline constexpr std::array<TextureSlotInfo, 14> kTextureSlots{{
    {"Base colour", &MaterialDesc::base_color_texture, "RGBA (sRGB)", "base_color_texture"},
    {"Metallic/roughness", &MaterialDesc::metallic_roughness_texture, "G roughness, B metallic", "metallic_roughness_texture"},
    {"Normal", &MaterialDesc::normal_texture, "RGB tangent space", "normal_texture"},
    {"Occlusion", &MaterialDesc::occlusion_texture, "R (export only)", "occlusion_texture"},
    {"Emission", &MaterialDesc::emissive_texture, "RGB (sRGB)", "emissive_texture"},
    {"Specular", &MaterialDesc::specular_texture, "A", "specular_texture"},
    {"Specular colour", &MaterialDesc::specular_color_texture, "RGB (sRGB)", "specular_color_texture"},
    {"Transmission", &MaterialDesc::transmission_texture, "R", "transmission_texture"},
    {"Thickness", &MaterialDesc::thickness_texture, "G", "thickness_texture"},
    {"Clearcoat", &MaterialDesc::clearcoat_texture, "R", "clearcoat_texture"},
    {"Clearcoat roughness", &MaterialDesc::clearcoat_roughness_texture, "G", "clearcoat_roughness_texture"},
    {"Clearcoat normal", &MaterialDesc::clearcoat_normal_texture, "RGB tangent space", "clearcoat_normal_texture"},
    {"Sheen colour", &MaterialDesc::sheen_color_texture, "RGB (sRGB)", "sheen_color_texture"},
    {"Sheen roughness", &MaterialDesc::sheen_roughness_texture, "A", "sheen_roughness_texture"},
}};

/// Calls f(info, slot) for every texture slot of `m`.
template <class M, class F>
void for_each_texture_slot(M& m, F&& f) {
    for (const TextureSlotInfo& info : kTextureSlots) f(info, m.*(info.member));
}

}  // namespace ptcr
