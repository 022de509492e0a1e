#pragma once
// ImGui widgets bound to Document fields: each edit is one undo step and reaches the renderer
// live. The pattern (see engine/editor/document.h):
//   - the widget works on a copy of the field; on the first change of an interaction the
//     document's edit step opens (snapshot before the change), the field is assigned and
//     update_edit(kind) bumps the version every frame of a drag;
//   - the step closes when no ImGui item is active any more (mouse released, text input left,
//     checkbox or combo clicked), so one slider drag = one undo step.
// Values outside their sane range (typed with Ctrl+click, or loaded from a file) are clamped
// on edit and flagged with a visible warning line.
#include <cstring>
#include <string>

#include "engine/editor/document.h"

namespace ptcr::ui {

/// Closes the open edit step once no widget is active. Every draw_*_panel calls it; the viewer
/// may call it once per frame too. Code outside the panels must therefore not keep a step open
/// across frames (object drags use Document::set_object_transform merging instead).
void close_idle_edit(Document& doc);

/// An ImGui label without its "##id" suffix (for undo labels).
/// ("##Visible", a hidden label, gives "Visible".)
inline std::string visible_label(const char* label) {
    if (label[0] == '#' && label[1] == '#') return label + 2;
    return std::string(label, std::strcspn(label, "#"));
}

/// Assigns `value` to `field` inside an edit step labelled `undo_label` (opened if needed) and
/// signals `kind`. Returns true when the value differed.
/// The edit-step tag of a widget labelled `label` in the current ImGui ID scope.
uint64_t widget_tag(const char* label);

/// A step opened by another widget (e.g. a name still being typed when a checkbox is clicked)
/// is closed first, so that each widget interaction is its own undo step.
template <class T>
bool assign_field(Document& doc, T& field, const T& value, ChangeKind kind, const char* undo_label) {
    if (field == value) return false;
    const uint64_t tag = widget_tag(undo_label);
    if (doc.edit_open() && doc.edit_tag() != tag) doc.end_edit(ChangeKind::None);
    if (!doc.edit_open()) {
        doc.begin_edit(visible_label(undo_label));
        doc.set_edit_tag(tag);
    }
    field = value;
    doc.update_edit(kind);
    return true;
}

/// Field references come from doc.scene_for_edit(); the widgets only write through assign_field.
bool edit_float(Document& doc, const char* label, float& field, ChangeKind kind, float lo, float hi,
                float speed = 0.01f, const char* format = "%.3f");
bool edit_double(Document& doc, const char* label, double& field, ChangeKind kind, double lo, double hi,
                 float speed = 0.01f, const char* format = "%.3f");
bool edit_int(Document& doc, const char* label, int& field, ChangeKind kind, int lo, int hi);
/// Linear RGB colour; `hdr` allows components above 1 (emission, radiance). Components are
/// clamped to [0, max_value].
bool edit_color(Document& doc, const char* label, Vec3& field, ChangeKind kind, bool hdr, float max_value = 1.0f);
/// Any Vec3 (positions, coefficients) with per-component bounds.
bool edit_vec3(Document& doc, const char* label, Vec3& field, ChangeKind kind, float lo, float hi,
               float speed = 0.01f, const char* format = "%.3f");
bool edit_vec3d(Document& doc, const char* label, Vec3d& field, ChangeKind kind, double lo, double hi,
                float speed = 0.01f, const char* format = "%.3f");
bool edit_bool(Document& doc, const char* label, bool& field, ChangeKind kind);
bool edit_text(Document& doc, const char* label, std::string& field, ChangeKind kind);
/// An angle stored in radians, edited in degrees.
bool edit_angle_rad(Document& doc, const char* label, float& radians, ChangeKind kind, float lo_deg, float hi_deg);
/// Translate / Rotate (XYZ Euler degrees) / Scale fields decomposed from `transform` and
/// recomposed into it (compose_trs). The angles being typed are kept while they still describe
/// the matrix, so a rotation dragged through +-90 degrees does not jump. Shear is flagged.
void edit_transform(Document& doc, Mat4d& transform, ChangeKind kind);

/// A plain combo over `count` item names (no document involved).
bool combo_index(const char* label, int* index, const char* const* items, int count);
/// A combo editing an index field in [0, count).
bool edit_combo(Document& doc, const char* label, int& field, ChangeKind kind, const char* const* items, int count);
template <class E>
bool edit_enum(Document& doc, const char* label, E& field, ChangeKind kind, const char* const* items, int count) {
    int v = static_cast<int>(field);
    bool changed = combo_index(label, &v, items, count) && assign_field(doc, field, static_cast<E>(v), kind, label);
    close_idle_edit(doc);
    return changed;
}

/// A wrapped explanatory note in the disabled-text colour.
void note_text(const std::string& text);
/// A yellow warning line (for clamped or suspicious values).
void warning_text(const std::string& text);
/// Hover help on the previous item.
void help_tooltip(const char* text);

}  // namespace ptcr::ui
