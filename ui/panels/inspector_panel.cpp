// The object inspector: name, transform as translate / rotate / scale, material, visibility.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/editor/trs.h"
#include "ui/panels/edit_widgets.h"
#include "ui/panels/scene_panels.h"

namespace ptcr::ui {

namespace {

/// Euler angles are ambiguous (and jump near +-90 degrees of y), so the angles last typed are
/// kept in ImGui's window storage and reused while they still describe the transform.
Trs stable_trs(const Mat4d& m, bool* exact) {
    Trs t;
    *exact = decompose_trs(m, &t);
    ImGuiStorage* st = ImGui::GetStateStorage();
    Trs cached = t;
    const char* keys[3] = {"rot cache x", "rot cache y", "rot cache z"};
    for (int i = 0; i < 3; ++i) cached.rotation_deg[i] = static_cast<double>(st->GetFloat(ImGui::GetID(keys[i]), 0.0f));
    Mat4d r = compose_trs(cached);
    double err = 0.0;
    for (int c = 0; c < 3; ++c) err = std::max(err, glm::length(r[c] - m[c]));
    if (err < 1e-5 * std::max(1.0, glm::length(t.scale))) t.rotation_deg = cached.rotation_deg;
    return t;
}

void remember_rotation(const Vec3d& rot) {
    ImGuiStorage* st = ImGui::GetStateStorage();
    const char* keys[3] = {"rot cache x", "rot cache y", "rot cache z"};
    for (int i = 0; i < 3; ++i) st->SetFloat(ImGui::GetID(keys[i]), static_cast<float>(rot[i]));
}

void transform_editor(Document& doc, ObjectDesc& o) {
    bool exact = true;
    Trs t = stable_trs(o.transform, &exact);
    Trs edited = t;
    bool changed = false;
    // Edit copies of the components, then write the recomposed matrix through the document.
    changed |= ImGui::DragScalarN("Translate", ImGuiDataType_Double, &edited.translation.x, 3, 0.01f, nullptr, nullptr, "%.3f");
    changed |= ImGui::DragScalarN("Rotate", ImGuiDataType_Double, &edited.rotation_deg.x, 3, 0.5f, nullptr, nullptr, "%.1f");
    help_tooltip("XYZ Euler angles in degrees, applied X, then Y, then Z");
    changed |= ImGui::DragScalarN("Scale", ImGuiDataType_Double, &edited.scale.x, 3, 0.005f, nullptr, nullptr, "%.3f");
    bool clamped = false;
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(edited.translation[i]) || std::fabs(edited.translation[i]) > 1e7) {
            edited.translation[i] = t.translation[i];
            clamped = true;
        }
        if (!std::isfinite(edited.rotation_deg[i])) {
            edited.rotation_deg[i] = t.rotation_deg[i];
            clamped = true;
        }
        if (!std::isfinite(edited.scale[i]) || std::fabs(edited.scale[i]) < 1e-6 || std::fabs(edited.scale[i]) > 1e7) {
            edited.scale[i] = std::clamp(std::isfinite(edited.scale[i]) ? std::fabs(edited.scale[i]) : 1.0, 1e-6, 1e7);
            clamped = true;
        }
    }
    if (changed) {
        remember_rotation(edited.rotation_deg);
        assign_field(doc, o.transform, compose_trs(edited), ChangeKind::Transforms, "Transform");
    }
    close_idle_edit(doc);
    if (clamped) warning_text("Scale must be non-zero and finite; values are limited to 1e-6 .. 1e7.");
    if (!exact) warning_text("This transform has shear: editing it replaces it with the nearest translate/rotate/scale.");
}

void material_editor(Document& doc, int object) {
    SceneDesc& s = doc.scene_for_edit();
    ObjectDesc& o = s.objects[static_cast<size_t>(object)];
    std::vector<std::string> names{"(default grey)"};
    for (size_t i = 0; i < s.materials.size(); ++i)
        names.push_back(s.materials[i].name.empty() ? "material " + std::to_string(i) : s.materials[i].name);
    std::vector<const char*> items;
    for (const std::string& n : names) items.push_back(n.c_str());
    // Index 0 is "none" (-1).
    int index = o.material >= 0 && o.material < static_cast<int>(s.materials.size()) ? o.material + 1 : 0;
    if (combo_index("Material", &index, items.data(), static_cast<int>(items.size())))
        assign_field(doc, o.material, index - 1, ChangeKind::Materials, "Assign material");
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
        ImGui::TextDisabled("No object selected (click one in the view or the outline).");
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
    transform_editor(doc, s.objects[static_cast<size_t>(sel)]);
    if (ImGui::Button("Reset transform"))
        assign_field(doc, s.objects[static_cast<size_t>(sel)].transform, Mat4d(1.0), ChangeKind::Transforms, "Reset transform");
    close_idle_edit(doc);
    ImGui::Separator();
    material_editor(doc, sel);
    ImGui::PopID();
    ImGui::End();
}

}  // namespace ptcr::ui
