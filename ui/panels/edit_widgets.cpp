#include "ui/panels/edit_widgets.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ptcr::ui {

namespace {

/// Clamps into [lo, hi]; non-finite values become `fallback`. Reports whether it had to.
template <class T>
bool sanitise(T& v, T lo, T hi, T fallback) {
    if (!std::isfinite(static_cast<double>(v))) {
        v = fallback;
        return true;
    }
    if (v < lo) { v = lo; return true; }
    if (v > hi) { v = hi; return true; }
    return false;
}

/// Remembers (per window, per widget id) that the last edit was clamped, to keep the warning
/// visible until the next edit of that widget.
/// The flag's key is derived from the widget's label in the current ID stack.
ImGuiID flag_key(const char* label) { return ImGui::GetID(label) ^ 0x5a17c1a3u; }
void set_clamped_flag(const char* label, bool clamped) { ImGui::GetStateStorage()->SetBool(flag_key(label), clamped); }
bool clamped_flag(const char* label) { return ImGui::GetStateStorage()->GetBool(flag_key(label), false); }

template <class T>
void range_warning(const char* label, T lo, T hi, bool was_out_of_range) {
    if (was_out_of_range || clamped_flag(label)) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s: outside [%g, %g], clamped on edit", visible_label(label).c_str(),
                      static_cast<double>(lo), static_cast<double>(hi));
        warning_text(buf);
    }
}

template <class T>
bool edit_scalar(Document& doc, const char* label, T& field, ChangeKind kind, T lo, T hi, float speed,
                 const char* format, ImGuiDataType type) {
    T v = field;
    const bool out_of_range = !std::isfinite(static_cast<double>(v)) || v < lo || v > hi;
    bool changed = ImGui::DragScalar(label, type, &v, speed, &lo, &hi, format);
    bool assigned = false;
    if (changed) {
        T fallback = std::clamp(T(0), lo, hi);
        set_clamped_flag(label, sanitise(v, lo, hi, fallback));
        assigned = assign_field(doc, field, v, kind, label);
    }
    range_warning(label, lo, hi, out_of_range && !changed);
    close_idle_edit(doc);
    return assigned;
}

}  // namespace

uint64_t widget_tag(const char* label) { return 0x100000000ull | ImGui::GetID(label); }

void close_idle_edit(Document& doc) {
    if (doc.edit_open() && !ImGui::IsAnyItemActive()) doc.end_edit(ChangeKind::None);
}

void warning_text(const std::string& text) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.8f, 0.25f, 1.0f));
    ImGui::TextWrapped("%s", text.c_str());
    ImGui::PopStyleColor();
}

void note_text(const std::string& text) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s", text.c_str());
    ImGui::PopStyleColor();
}

void help_tooltip(const char* text) {
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

bool edit_float(Document& doc, const char* label, float& field, ChangeKind kind, float lo, float hi, float speed,
                const char* format) {
    return edit_scalar(doc, label, field, kind, lo, hi, speed, format, ImGuiDataType_Float);
}

bool edit_double(Document& doc, const char* label, double& field, ChangeKind kind, double lo, double hi,
                 float speed, const char* format) {
    return edit_scalar(doc, label, field, kind, lo, hi, speed, format, ImGuiDataType_Double);
}

bool edit_int(Document& doc, const char* label, int& field, ChangeKind kind, int lo, int hi) {
    int v = field;
    const bool out_of_range = v < lo || v > hi;
    bool changed = ImGui::DragInt(label, &v, 0.25f, lo, hi);
    bool assigned = false;
    if (changed) {
        set_clamped_flag(label, v < lo || v > hi);
        v = std::clamp(v, lo, hi);
        assigned = assign_field(doc, field, v, kind, label);
    }
    range_warning(label, lo, hi, out_of_range && !changed);
    close_idle_edit(doc);
    return assigned;
}

bool edit_color(Document& doc, const char* label, Vec3& field, ChangeKind kind, bool hdr, float max_value) {
    Vec3 v = field;
    const bool out_of_range = !is_finite(v) || glm::any(glm::lessThan(v, Vec3(0.0f))) ||
                              glm::any(glm::greaterThan(v, Vec3(max_value)));
    ImGuiColorEditFlags flags = ImGuiColorEditFlags_Float;
    if (hdr) flags |= ImGuiColorEditFlags_HDR;
    bool changed = ImGui::ColorEdit3(label, &v.x, flags);
    bool assigned = false;
    if (changed) {
        bool clamped = false;
        for (int i = 0; i < 3; ++i) clamped = sanitise(v[i], 0.0f, max_value, 0.0f) || clamped;
        set_clamped_flag(label, clamped);
        assigned = assign_field(doc, field, v, kind, label);
    }
    range_warning(label, 0.0f, max_value, out_of_range && !changed);
    close_idle_edit(doc);
    return assigned;
}

bool edit_vec3(Document& doc, const char* label, Vec3& field, ChangeKind kind, float lo, float hi, float speed,
               const char* format) {
    Vec3 v = field;
    const bool out_of_range = !is_finite(v) || glm::any(glm::lessThan(v, Vec3(lo))) || glm::any(glm::greaterThan(v, Vec3(hi)));
    bool changed = ImGui::DragFloat3(label, &v.x, speed, lo, hi, format);
    bool assigned = false;
    if (changed) {
        bool clamped = false;
        for (int i = 0; i < 3; ++i) clamped = sanitise(v[i], lo, hi, std::clamp(0.0f, lo, hi)) || clamped;
        set_clamped_flag(label, clamped);
        assigned = assign_field(doc, field, v, kind, label);
    }
    range_warning(label, lo, hi, out_of_range && !changed);
    close_idle_edit(doc);
    return assigned;
}

bool edit_vec3d(Document& doc, const char* label, Vec3d& field, ChangeKind kind, double lo, double hi, float speed,
                const char* format) {
    Vec3d v = field;
    const bool out_of_range = !is_finite(v) || glm::any(glm::lessThan(v, Vec3d(lo))) || glm::any(glm::greaterThan(v, Vec3d(hi)));
    bool changed = ImGui::DragScalarN(label, ImGuiDataType_Double, &v.x, 3, speed, &lo, &hi, format);
    bool assigned = false;
    if (changed) {
        bool clamped = false;
        for (int i = 0; i < 3; ++i) clamped = sanitise(v[i], lo, hi, std::clamp(0.0, lo, hi)) || clamped;
        set_clamped_flag(label, clamped);
        assigned = assign_field(doc, field, v, kind, label);
    }
    range_warning(label, lo, hi, out_of_range && !changed);
    close_idle_edit(doc);
    return assigned;
}

bool edit_bool(Document& doc, const char* label, bool& field, ChangeKind kind) {
    bool v = field;
    bool assigned = ImGui::Checkbox(label, &v) && assign_field(doc, field, v, kind, label);
    close_idle_edit(doc);
    return assigned;
}

bool edit_text(Document& doc, const char* label, std::string& field, ChangeKind kind) {
    std::string v = field;
    bool assigned = ImGui::InputText(label, &v) && assign_field(doc, field, v, kind, label);
    close_idle_edit(doc);
    return assigned;
}

bool edit_angle_rad(Document& doc, const char* label, float& radians, ChangeKind kind, float lo_deg, float hi_deg) {
    float deg = glm::degrees(radians);
    float before = deg;
    const bool out_of_range = !std::isfinite(deg) || deg < lo_deg || deg > hi_deg;
    bool changed = ImGui::DragFloat(label, &deg, 0.25f, lo_deg, hi_deg, "%.1f deg");
    bool assigned = false;
    if (changed && deg != before) {
        set_clamped_flag(label, sanitise(deg, lo_deg, hi_deg, std::clamp(0.0f, lo_deg, hi_deg)));
        assigned = assign_field(doc, radians, glm::radians(deg), kind, label);
    }
    range_warning(label, lo_deg, hi_deg, out_of_range && !changed);
    close_idle_edit(doc);
    return assigned;
}

bool combo_index(const char* label, int* index, const char* const* items, int count) {
    const char* preview = *index >= 0 && *index < count ? items[*index] : "(invalid)";
    bool changed = false;
    if (ImGui::BeginCombo(label, preview)) {
        for (int i = 0; i < count; ++i) {
            const bool selected = i == *index;
            ImGui::PushID(i);  // items may share a name
            if (ImGui::Selectable(items[i], selected) && !selected) {
                *index = i;
                changed = true;
            }
            if (selected) ImGui::SetItemDefaultFocus();
            ImGui::PopID();
        }
        ImGui::EndCombo();
    }
    return changed;
}

bool edit_combo(Document& doc, const char* label, int& field, ChangeKind kind, const char* const* items, int count) {
    int v = field;
    bool assigned = combo_index(label, &v, items, count) && assign_field(doc, field, v, kind, label);
    close_idle_edit(doc);
    return assigned;
}

}  // namespace ptcr::ui
