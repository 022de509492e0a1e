// Punctual lights (LightDesc): add, edit, delete.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/editor/manipulate.h"
#include "ui/panels/edit_widgets.h"
#include "ui/panels/scene_panels.h"

namespace ptcr::ui {

namespace {

constexpr ChangeKind kLight = ChangeKind::Lighting;

/// A new light above the middle of the scene, bright enough to see at the scene's scale.
LightDesc new_light(const SceneDesc& s, LightDesc::Kind kind) {
    Aabb3d b = scene_world_bounds(s);
    Vec3d centre = b.empty() ? Vec3d(0.0) : b.center();
    double radius = b.empty() ? 1.0 : std::max(0.5 * glm::length(b.extent()), 1e-3);
    LightDesc l;
    l.kind = kind;
    static const char* const names[] = {"point light", "spot light", "sun light"};
    l.name = names[static_cast<int>(kind)];
    Vec3d pos = centre + Vec3d(0.0, 0.9 * radius, 0.0);
    Vec3d dir{0, -1, 0};
    if (kind == LightDesc::Kind::Directional) {
        dir = glm::normalize(Vec3d(-0.3, -1.0, -0.4));
        l.intensity = 3.0f;  // lux
    } else {
        l.intensity = static_cast<float>(std::max(1.0, radius * radius));  // candela
    }
    l.transform = look_transform(pos, dir);
    return l;
}

void light_editor(Document& doc, LightDesc& l) {
    edit_text(doc, "Name", l.name, ChangeKind::Metadata);
    static const char* const kinds[] = {"point", "spot", "directional"};
    edit_enum(doc, "Kind", l.kind, kLight, kinds, 3);
    edit_color(doc, "Colour", l.color, kLight, false);
    const bool directional = l.kind == LightDesc::Kind::Directional;
    edit_float(doc, directional ? "Illuminance (lux)" : "Intensity (cd)", l.intensity, kLight, 0.0f, 1e9f, 0.05f, "%.4g");
    if (!directional) {
        edit_float(doc, "Range", l.range, kLight, 0.0f, 1e9f, 0.05f, "%.4g");
        help_tooltip("0 = infinite (KHR_lights_punctual range)");
        Vec3d pos(l.transform[3]);
        if (edit_vec3d(doc, "Position", pos, kLight, -1e7, 1e7))
            l.transform[3] = glm::dvec4(pos, 1.0);  // the edit step is open: assign directly
        close_idle_edit(doc);
    }
    if (l.kind != LightDesc::Kind::Point) {
        Vec3d dir = forward_axis(l.transform);
        Vec3d before = dir;
        if (ImGui::DragScalarN("Direction", ImGuiDataType_Double, &dir.x, 3, 0.01f, nullptr, nullptr, "%.3f") &&
            dir != before && glm::length(dir) > 1e-9 && is_finite(dir))
            assign_field(doc, l.transform, look_transform(Vec3d(l.transform[3]), dir), kLight, "Light direction");
        close_idle_edit(doc);
        help_tooltip("where the light points (normalized on edit)");
    }
    if (l.kind == LightDesc::Kind::Spot) {
        edit_angle_rad(doc, "Inner cone", l.inner_cone, kLight, 0.0f, 90.0f);
        edit_angle_rad(doc, "Outer cone", l.outer_cone, kLight, 0.0f, 90.0f);
        if (l.inner_cone > l.outer_cone) {
            // Clamped while the user edits a cone; a file's value is only flagged.
            if (doc.edit_open()) {  // joins the cone edit's own step
                l.inner_cone = l.outer_cone;
                doc.update_edit(kLight);
            }
            warning_text("The inner cone must not be wider than the outer cone (clamped on edit).");
        }
    }
}

}  // namespace

void draw_lights_panel(Document& doc, bool* open) {
    close_idle_edit(doc);
    if (!ImGui::Begin("Lights", open)) {
        ImGui::End();
        return;
    }
    SceneDesc& s = doc.scene_for_edit();
    const struct {
        const char* label;
        LightDesc::Kind kind;
    } adds[] = {{"Add point", LightDesc::Kind::Point}, {"Add spot", LightDesc::Kind::Spot},
                {"Add directional", LightDesc::Kind::Directional}};
    for (const auto& a : adds) {
        if (a.kind != LightDesc::Kind::Point) ImGui::SameLine();
        if (ImGui::Button(a.label)) {
            doc.begin_edit(a.label);
            s.lights.push_back(new_light(s, a.kind));
            doc.end_edit(kLight);
        }
    }
    if (s.lights.empty()) note_text("No punctual lights (emissive surfaces, sky and sun light the scene).");
    for (size_t i = 0; i < s.lights.size(); ++i) {
        ImGui::PushID(static_cast<int>(i));
        std::string title = (s.lights[i].name.empty() ? "light " + std::to_string(i) : s.lights[i].name) + "###light";
        bool keep = true;
        if (ImGui::CollapsingHeader(title.c_str(), &keep, ImGuiTreeNodeFlags_DefaultOpen)) light_editor(doc, s.lights[i]);
        ImGui::PopID();
        if (!keep) {  // the header's close button
            doc.begin_edit("Delete light");
            s.lights.erase(s.lights.begin() + static_cast<std::ptrdiff_t>(i));
            doc.end_edit(kLight);
            break;
        }
    }
    ImGui::End();
}

}  // namespace ptcr::ui
