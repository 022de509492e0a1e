// The object inspector: name, transform as translate / rotate / scale, material, visibility.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "ui/panels/edit_widgets.h"
#include "ui/panels/scene_panels.h"

namespace ptcr::ui {

namespace {

void material_editor(Document& doc, int object) {
    SceneDesc& s = doc.scene_for_edit();
    ObjectDesc& o = s.objects[static_cast<size_t>(object)];
    auto material_name = [&](int m) {
        if (m < 0 || m >= static_cast<int>(s.materials.size())) return std::string("(default grey)");
        const std::string& n = s.materials[static_cast<size_t>(m)].name;
        return n.empty() ? "material " + std::to_string(m) : n;
    };
    // The list is built only while the combo is open, and only its visible rows.
    int chosen = o.material;
    if (ImGui::BeginCombo("Material", material_name(o.material).c_str())) {
        ImGuiListClipper clipper;
        clipper.Begin(static_cast<int>(s.materials.size()) + 1);
        while (clipper.Step())
            for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
                ImGui::PushID(row);
                if (ImGui::Selectable(material_name(row - 1).c_str(), row - 1 == o.material)) chosen = row - 1;
                ImGui::PopID();
            }
        ImGui::EndCombo();
    }
    if (chosen != o.material) assign_field(doc, o.material, chosen, ChangeKind::Materials, "Assign material");
    close_idle_edit(doc);
    if (o.material >= static_cast<int>(s.materials.size())) warning_text("The material index is out of range: the default grey is used.");
    if (ImGui::Button("New material")) {
        doc.begin_edit("New material");
        MaterialDesc m = o.material >= 0 && o.material < static_cast<int>(s.materials.size())
                             ? s.materials[static_cast<size_t>(o.material)]
                             : diffuse_material("", Vec3(0.8f));
        m.name = (o.name.empty() ? std::string("object") : o.name) + " material";
        s.objects[static_cast<size_t>(object)].material = s.add_material(std::move(m));
        doc.end_edit(ChangeKind::Materials);
    }
    help_tooltip("a copy of the current material, used by this object only");
    const int users = [&] {
        int n = 0;
        for (const ObjectDesc& other : s.objects) n += other.material == s.objects[static_cast<size_t>(object)].material;
        return n;
    }();
    if (users > 1) {
        ImGui::SameLine();
        ImGui::TextDisabled("shared by %d objects", users);
    }
}

}  // namespace

void draw_inspector_panel(Document& doc, bool* open) {
    close_idle_edit(doc);
    if (!ImGui::Begin("Inspector", open)) {
        ImGui::End();
        return;
    }
    const int sel = doc.selected();
    SceneDesc& s = doc.scene_for_edit();
    if (sel < 0 || sel >= static_cast<int>(s.objects.size())) {
        note_text("No object selected: click one in the view or the outline.");
        ImGui::End();
        return;
    }
    ImGui::PushID(sel);
    ObjectDesc& o = s.objects[static_cast<size_t>(sel)];
    edit_text(doc, "Name", o.name, ChangeKind::Metadata);
    static const char* const shapes[] = {"mesh", "sphere", "quad", "box"};
    if (o.shape == ShapeKind::Mesh) {
        if (o.mesh >= 0 && o.mesh < static_cast<int>(s.meshes.size())) {
            const MeshDesc& m = s.meshes[static_cast<size_t>(o.mesh)];
            ImGui::TextDisabled("mesh '%s': %zu triangles, %zu vertices", m.name.c_str(), m.indices.size() / 3, m.positions.size());
        } else {
            warning_text("The mesh index is out of range: nothing is drawn.");
        }
    } else {
        ImGui::TextDisabled("shape: %s", shapes[static_cast<int>(o.shape)]);
    }
    edit_bool(doc, "Visible", o.visible, ChangeKind::Geometry);
    ImGui::Separator();
    edit_transform(doc, s.objects[static_cast<size_t>(sel)].transform, ChangeKind::Transforms);
    if (ImGui::Button("Reset transform"))
        assign_field(doc, s.objects[static_cast<size_t>(sel)].transform, Mat4d(1.0), ChangeKind::Transforms, "Reset transform");
    close_idle_edit(doc);
    ImGui::Separator();
    material_editor(doc, sel);
    ImGui::PopID();
    ImGui::End();
}

}  // namespace ptcr::ui
