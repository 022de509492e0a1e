// Translate / rotate / scale editing of an affine transform.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "engine/editor/trs.h"
#include "ui/panels/edit_widgets.h"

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

}  // namespace

void edit_transform(Document& doc, Mat4d& transform, ChangeKind kind) {
    bool exact = true;
    Trs t = stable_trs(transform, &exact);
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
        assign_field(doc, transform, compose_trs(edited), kind, "Transform");
    }
    close_idle_edit(doc);
    if (clamped) warning_text("Translate and scale are limited to 1e7 in size, scale to at least 1e-6; non-finite values are ignored.");
    if (!exact) warning_text("This transform has shear: editing it replaces it with the nearest translate/rotate/scale.");
}

}  // namespace ptcr::ui
