// The outline: objects, lights, cameras, sky and fog as a tree.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <string>

#include "engine/editor/manipulate.h"
#include "ui/panels/edit_widgets.h"
#include "ui/panels/scene_panels.h"

namespace ptcr::ui {

namespace {

std::string display_name(const std::string& name, const char* kind, size_t i) {
    return name.empty() ? std::string(kind) + " " + std::to_string(i) : name;
}

/// The rename field of a context menu (one undo step per rename).
void rename_field(Document& doc, std::string& name) {
    ImGui::SetNextItemWidth(200.0f);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    edit_text(doc, "##Rename", name, ChangeKind::Metadata);
    if (ImGui::IsItemDeactivatedAfterEdit()) ImGui::CloseCurrentPopup();
}

/// One object row; returns false when the object was deleted (indices shifted).
bool object_row(Document& doc, int id, bool selection_changed, OutlineActions* actions) {
    SceneDesc& s = doc.scene_for_edit();
    const size_t i = static_cast<size_t>(id);
    ImGui::PushID(id);
    edit_bool(doc, "##Visible", s.objects[i].visible, ChangeKind::Geometry);
    help_tooltip("visible");
    ImGui::SameLine();
    const char* shape = s.objects[i].shape == ShapeKind::Sphere ? " (sphere)"
                        : s.objects[i].shape == ShapeKind::Quad ? " (quad)"
                        : s.objects[i].shape == ShapeKind::Box  ? " (box)"
                                                                 : "";
    std::string label = display_name(s.objects[i].name, "object", i) + shape;
    if (ImGui::Selectable(label.c_str(), doc.selected() == id)) doc.select(id);
    if (selection_changed && doc.selected() == id && !ImGui::IsItemVisible()) ImGui::SetScrollHereY(0.5f);
    bool removed = false;
    if (ImGui::BeginPopupContextItem("object menu")) {
        doc.select(id);
        ImGui::TextDisabled("Rename");
        rename_field(doc, s.objects[i].name);
        if (ImGui::MenuItem("Frame") && actions) actions->frame_selection = true;
        if (ImGui::MenuItem("Duplicate")) doc.duplicate_object(id);
        if (ImGui::MenuItem("Delete")) {
            doc.delete_object(id);
            removed = true;
        }
        ImGui::EndPopup();
    }
    ImGui::PopID();
    return !removed;
}

void object_rows(Document& doc, OutlineActions* actions) {
    // Scroll to the selection when it changed elsewhere (a click in the view).
    ImGuiStorage* st = ImGui::GetStateStorage();
    const ImGuiID seen_key = ImGui::GetID("seen selection");
    const bool selection_changed = st->GetInt(seen_key, -1) != doc.selected();
    st->SetInt(seen_key, doc.selected());
    // Only the visible rows are drawn: scenes can have many thousands of objects.
    ImGuiListClipper clipper;
    clipper.Begin(static_cast<int>(doc.scene().objects.size()));
    if (selection_changed && doc.selected() >= 0) clipper.ForceDisplayRangeByIndices(doc.selected(), doc.selected() + 1);
    bool alive = true;
    while (clipper.Step())
        for (int row = clipper.DisplayStart; row < clipper.DisplayEnd && alive; ++row)
            if (row < static_cast<int>(doc.scene().objects.size())) alive = object_row(doc, row, selection_changed, actions);
}

void light_rows(Document& doc) {
    SceneDesc& s = doc.scene_for_edit();
    static const char* const kinds[] = {"point", "spot", "directional"};
    for (size_t i = 0; i < s.lights.size(); ++i) {
        ImGui::PushID(static_cast<int>(i));
        std::string label = display_name(s.lights[i].name, "light", i) + " (" +
                            kinds[static_cast<int>(s.lights[i].kind)] + ")";
        ImGui::BulletText("%s", label.c_str());
        bool removed = false;
        if (ImGui::BeginPopupContextItem("light menu")) {
            ImGui::TextDisabled("Rename");
            rename_field(doc, s.lights[i].name);
            if (ImGui::MenuItem("Delete")) {
                doc.begin_edit("Delete light");
                s.lights.erase(s.lights.begin() + static_cast<std::ptrdiff_t>(i));
                doc.end_edit(ChangeKind::Lighting);
                removed = true;
            }
            ImGui::EndPopup();
        }
        ImGui::PopID();
        if (removed) break;
    }
}

void camera_rows(Document& doc, OutlineActions* actions) {
    SceneDesc& s = doc.scene_for_edit();
    for (size_t i = 0; i < s.cameras.size(); ++i) {
        ImGui::PushID(static_cast<int>(i));
        std::string label = display_name(s.cameras[i].name, "camera", i);
        if (ImGui::Selectable(label.c_str(), false, ImGuiSelectableFlags_AllowDoubleClick) &&
            ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) && actions)
            actions->view_camera = static_cast<int>(i);
        help_tooltip("double-click to look through this camera");
        bool removed = false;
        if (ImGui::BeginPopupContextItem("camera menu")) {
            ImGui::TextDisabled("Rename");
            rename_field(doc, s.cameras[i].name);
            if (ImGui::MenuItem("Look through") && actions) actions->view_camera = static_cast<int>(i);
            if (ImGui::MenuItem("Delete")) {
                doc.begin_edit("Delete camera");
                s.cameras.erase(s.cameras.begin() + static_cast<std::ptrdiff_t>(i));
                doc.end_edit(ChangeKind::Camera);
                removed = true;
            }
            ImGui::EndPopup();
        }
        ImGui::PopID();
        if (removed) break;
    }
}

void add_primitive_buttons(Document& doc, const OutlineActions* actions) {
    CameraDesc cam;
    if (actions && actions->view) cam = *actions->view;
    else if (!doc.scene().cameras.empty()) cam = doc.scene().cameras.front();
    const double aspect = actions ? actions->view_aspect : 0.0;
    ImGui::TextUnformatted("Add");
    const struct {
        const char* label;
        ObjectDesc (*make)(const CameraDesc&, double, std::string);
        const char* name;
    } kinds[] = {{"Sphere", make_sphere_object, "sphere"}, {"Box", make_box_object, "box"}, {"Quad", make_quad_object, "quad"}};
    for (const auto& k : kinds) {
        ImGui::SameLine();
        if (ImGui::Button(k.label)) {
            std::string name = k.name + std::string(" ") + std::to_string(doc.scene().objects.size());
            doc.add_object(k.make(cam, aspect, name), diffuse_material(name + " material", Vec3(0.8f)));
        }
    }
    help_tooltip("placed in front of the camera, with a new grey diffuse material");
}

}  // namespace

void draw_outline_panel(Document& doc, bool* open, OutlineActions* actions) {
    close_idle_edit(doc);
    if (!ImGui::Begin("Outline", open)) {
        ImGui::End();
        return;
    }
    add_primitive_buttons(doc, actions);
    SceneDesc& s = doc.scene_for_edit();
    const ImGuiTreeNodeFlags open_flags = ImGuiTreeNodeFlags_DefaultOpen;
    std::string title = "Objects (" + std::to_string(s.objects.size()) + ")###objects";
    if (ImGui::TreeNodeEx(title.c_str(), open_flags)) {
        object_rows(doc, actions);
        ImGui::TreePop();
    }
    title = "Lights (" + std::to_string(s.lights.size()) + ")###lights";
    if (ImGui::TreeNodeEx(title.c_str(), open_flags)) {
        light_rows(doc);
        ImGui::TreePop();
    }
    title = "Cameras (" + std::to_string(s.cameras.size()) + ")###cameras";
    if (ImGui::TreeNodeEx(title.c_str())) {
        camera_rows(doc, actions);
        ImGui::TreePop();
    }
    if (ImGui::TreeNodeEx("Environment", open_flags)) {
        static const char* const bg[] = {"constant colour", "environment map", "sky"};
        ImGui::BulletText("Background: %s", bg[static_cast<int>(s.background.kind)]);
        edit_bool(doc, "Sun", s.sun.enabled, ChangeKind::Lighting);
        edit_bool(doc, "Fog", s.fog.enabled, ChangeKind::Lighting);
        ImGui::TreePop();
    }
    ImGui::End();
}

}  // namespace ptcr::ui
