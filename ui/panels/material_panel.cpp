// The material editor: every parameter of MaterialDesc (engine/scene_desc.h), grouped.
#include <imgui.h>

#include <string>
#include <vector>

#include "engine/material_slots.h"
#include "ui/panels/edit_widgets.h"
#include "ui/panels/scene_panels.h"

namespace ptcr::ui {

namespace {

constexpr ChangeKind kMat = ChangeKind::Materials;

const TextureSlotInfo& slot_info(TextureSlot MaterialDesc::*member) {
    for (const TextureSlotInfo& i : kTextureSlots)
        if (i.member == member) return i;
    return kTextureSlots[0];
}

/// One texture slot: texture (or none), UV set, scale and KHR_texture_transform.
void texture_slot(Document& doc, MaterialDesc& m, TextureSlot MaterialDesc::*member, bool show_scale = false) {
    const TextureSlotInfo& info = slot_info(member);
    TextureSlot& slot = m.*member;
    const SceneDesc& s = doc.scene();
    const bool valid = slot.texture >= 0 && slot.texture < static_cast<int>(s.textures.size());
    std::string current = !slot.present() ? "none"
                          : valid         ? (s.textures[static_cast<size_t>(slot.texture)].name.empty()
                                                 ? "texture " + std::to_string(slot.texture)
                                                 : s.textures[static_cast<size_t>(slot.texture)].name)
                                          : "invalid index " + std::to_string(slot.texture);
    std::string header = std::string(info.label) + " texture: " + current + "###" + info.label;
    ImGui::PushID(info.label);
    if (ImGui::TreeNode(header.c_str())) {
        std::vector<std::string> names{"none"};
        for (size_t i = 0; i < s.textures.size(); ++i) {
            const TextureDesc& t = s.textures[i];
            std::string n = t.name.empty() ? "texture " + std::to_string(i) : t.name;
            if (t.kind == TextureDesc::Kind::Checker) n += " (checker)";
            else if (t.image >= 0 && t.image < static_cast<int>(s.images.size()))
                n += " (" + std::to_string(s.images[static_cast<size_t>(t.image)].width) + "x" +
                     std::to_string(s.images[static_cast<size_t>(t.image)].height) + ")";
            names.push_back(n);
        }
        std::vector<const char*> items;
        for (const std::string& n : names) items.push_back(n.c_str());
        int index = valid ? slot.texture + 1 : 0;
        if (combo_index("Texture", &index, items.data(), static_cast<int>(items.size())))
            assign_field(doc, slot.texture, index - 1, kMat, "Texture");
        close_idle_edit(doc);
        ImGui::TextDisabled("uses %s", info.channels);
        static const char* const uv_sets[] = {"TEXCOORD_0", "TEXCOORD_1"};
        edit_combo(doc, "UV set", slot.texcoord, kMat, uv_sets, 2);
        if (show_scale) edit_float(doc, "Scale", slot.scale, kMat, 0.0f, 10.0f);
        Vec2 off = slot.transform.offset, sc = slot.transform.scale;
        if (ImGui::DragFloat2("UV offset", &off.x, 0.005f, -1e4f, 1e4f) && is_finite(Vec3(off, 0.0f)))
            assign_field(doc, slot.transform.offset, off, kMat, "UV offset");
        close_idle_edit(doc);
        edit_angle_rad(doc, "UV rotation", slot.transform.rotation, kMat, -360.0f, 360.0f);
        if (ImGui::DragFloat2("UV scale", &sc.x, 0.005f, -1e4f, 1e4f) && is_finite(Vec3(sc, 0.0f)))
            assign_field(doc, slot.transform.scale, sc, kMat, "UV scale");
        close_idle_edit(doc);
        ImGui::TreePop();
    }
    ImGui::PopID();
}

void section_base(Document& doc, MaterialDesc& m) {
    edit_color(doc, "Base colour", m.base_color, kMat, false);
    texture_slot(doc, m, &MaterialDesc::base_color_texture);
    edit_bool(doc, "Double sided", m.double_sided, kMat);
    help_tooltip("shade back faces like front faces (glTF doubleSided)");
    texture_slot(doc, m, &MaterialDesc::normal_texture, true);
    texture_slot(doc, m, &MaterialDesc::occlusion_texture, true);
}

void section_metal(Document& doc, MaterialDesc& m) {
    edit_float(doc, "Metallic", m.metallic, kMat, 0.0f, 1.0f);
    edit_float(doc, "Roughness", m.roughness, kMat, 0.0f, 1.0f);
    edit_color(doc, "Edge tint", m.edge_tint, kMat, false);
    help_tooltip("metal colour at grazing angles (Schlick f90); white = glTF");
    texture_slot(doc, m, &MaterialDesc::metallic_roughness_texture);
}

void section_emission(Document& doc, MaterialDesc& m) {
    edit_color(doc, "Emission", m.emission, kMat, true, 1e6f);
    help_tooltip("emitted radiance, W/sr/m^2 (linear RGB; values above 1 allowed)");
    edit_bool(doc, "Two-sided emission", m.two_sided_emission, kMat);
    edit_bool(doc, "Cosine emission", m.cosine_emission, kMat);
    help_tooltip("brightest head-on, falling off with the angle (off = uniform radiance)");
    texture_slot(doc, m, &MaterialDesc::emissive_texture);
}

void section_alpha(Document& doc, MaterialDesc& m) {
    static const char* const modes[] = {"opaque", "mask", "blend"};
    edit_enum(doc, "Alpha mode", m.alpha_mode, kMat, modes, 3);
    edit_float(doc, "Alpha", m.alpha, kMat, 0.0f, 1.0f);
    if (m.alpha_mode == AlphaMode::Mask) edit_float(doc, "Alpha cutoff", m.alpha_cutoff, kMat, 0.0f, 1.0f);
    if (m.alpha_mode == AlphaMode::Opaque && m.alpha < 1.0f) note_text("alpha is ignored when opaque");
}

void section_specular(Document& doc, MaterialDesc& m) {
    edit_float(doc, "IOR", m.ior, kMat, 1.0f, 4.0f);
    edit_float(doc, "Specular", m.specular, kMat, 0.0f, 1.0f);
    help_tooltip("strength of the dielectric specular layer (KHR_materials_specular; glTF default 1)");
    edit_color(doc, "Specular colour", m.specular_color, kMat, true, 10.0f);
    texture_slot(doc, m, &MaterialDesc::specular_texture);
    texture_slot(doc, m, &MaterialDesc::specular_color_texture);
}

void section_transmission(Document& doc, MaterialDesc& m) {
    edit_float(doc, "Transmission", m.transmission, kMat, 0.0f, 1.0f);
    texture_slot(doc, m, &MaterialDesc::transmission_texture);
    edit_float(doc, "Thickness", m.thickness, kMat, 0.0f, 1e6f);
    help_tooltip("0 = thin-walled; > 0 = a closed volume (refraction, absorption, interior)");
    texture_slot(doc, m, &MaterialDesc::thickness_texture);
    bool finite = std::isfinite(m.attenuation_distance);
    bool want_finite = finite;
    if (ImGui::Checkbox("Absorbing", &want_finite) && want_finite != finite)
        assign_field(doc, m.attenuation_distance, want_finite ? 1.0f : kInfinity, kMat, "Attenuation distance");
    close_idle_edit(doc);
    help_tooltip("Beer-Lambert absorption: light keeps `attenuation colour` after `attenuation distance`");
    if (std::isfinite(m.attenuation_distance))
        edit_float(doc, "Attenuation distance", m.attenuation_distance, kMat, 1e-6f, 1e9f, 0.01f, "%.4g");
    edit_color(doc, "Attenuation colour", m.attenuation_color, kMat, false);
}

void section_interior(Document& doc, MaterialDesc& m) {
    edit_vec3(doc, "Scattering (sigma_s)", m.interior_scattering, kMat, 0.0f, 1e6f, 0.01f, "%.4g");
    help_tooltip("per unit length; absorption comes from the attenuation distance and colour");
    edit_float(doc, "Phase g", m.interior_g, kMat, -0.99f, 0.99f);
    help_tooltip("Henyey-Greenstein asymmetry: < 0 back-scattering, > 0 forward");
    if (m.thickness <= 0.0f && max_component(m.interior_scattering) > 0.0f)
        warning_text("Only volumetric materials (thickness > 0) on closed objects have an interior.");
}

void section_clearcoat(Document& doc, MaterialDesc& m) {
    edit_float(doc, "Clearcoat", m.clearcoat, kMat, 0.0f, 1.0f);
    texture_slot(doc, m, &MaterialDesc::clearcoat_texture);
    edit_float(doc, "Clearcoat roughness", m.clearcoat_roughness, kMat, 0.0f, 1.0f);
    texture_slot(doc, m, &MaterialDesc::clearcoat_roughness_texture);
    texture_slot(doc, m, &MaterialDesc::clearcoat_normal_texture, true);
}

void section_sheen(Document& doc, MaterialDesc& m) {
    edit_color(doc, "Sheen colour", m.sheen_color, kMat, false);
    texture_slot(doc, m, &MaterialDesc::sheen_color_texture);
    edit_float(doc, "Sheen roughness", m.sheen_roughness, kMat, 0.0f, 1.0f);
    texture_slot(doc, m, &MaterialDesc::sheen_roughness_texture);
}

}  // namespace

void draw_material_panel(Document& doc, bool* open) {
    close_idle_edit(doc);
    if (!ImGui::Begin("Material", open)) {
        ImGui::End();
        return;
    }
    SceneDesc& s = doc.scene_for_edit();
    const int sel = doc.selected();
    if (sel < 0 || sel >= static_cast<int>(s.objects.size())) {
        note_text("No object selected: click one in the view or the outline.");
        ImGui::End();
        return;
    }
    const int mat = s.objects[static_cast<size_t>(sel)].material;
    if (mat < 0 || mat >= static_cast<int>(s.materials.size())) {
        ImGui::TextDisabled("The object uses the default grey material.");
        ImGui::TextDisabled("Press \"New material\" in the inspector to give it one.");
        ImGui::End();
        return;
    }
    MaterialDesc& m = s.materials[static_cast<size_t>(mat)];
    ImGui::PushID(mat);
    edit_text(doc, "Name", m.name, ChangeKind::Metadata);
    int users = 0;
    for (const ObjectDesc& o : s.objects) users += o.material == mat;
    ImGui::TextDisabled("material %d, used by %d object%s", mat, users, users == 1 ? "" : "s");
    edit_bool(doc, "Unlit", m.unlit, kMat);
    help_tooltip("KHR_materials_unlit: the base colour is emitted as is, no shading");
    struct Section {
        const char* title;
        void (*draw)(Document&, MaterialDesc&);
        bool open;
    };
    const Section sections[] = {
        {"Base", section_base, true},
        {"Metal / roughness", section_metal, true},
        {"Emission", section_emission, false},
        {"Alpha", section_alpha, false},
        {"Specular", section_specular, false},
        {"Transmission / volume", section_transmission, false},
        {"Interior medium", section_interior, false},
        {"Clearcoat", section_clearcoat, false},
        {"Sheen", section_sheen, false},
    };
    for (const Section& sec : sections)
        if (ImGui::CollapsingHeader(sec.title, sec.open ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
            ImGui::PushID(sec.title);
            sec.draw(doc, m);
            ImGui::PopID();
        }
    ImGui::PopID();
    ImGui::End();
}

}  // namespace ptcr::ui
