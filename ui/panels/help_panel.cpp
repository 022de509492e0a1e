// The Controls panel: the mouse and keyboard controls (ui/panels/view_panels.h).
#include <imgui.h>

#include "ui/panels/view_panels.h"

namespace ptcr::ui {

void help_panel(bool* open) {
    ImGui::SetNextWindowPos(ImVec2(330, 60), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Controls", open, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::End();
        return;
    }
    static const char* rows[][2] = {
        {"LMB drag (background)", "orbit"}, {"MMB drag / Alt+LMB drag", "orbit"},
        {"RMB drag / Shift+MMB / Shift+LMB", "pan"}, {"Wheel", "zoom"},
        {"LMB click", "select object"}, {"LMB drag on selection", "move it in the view plane"},
        {"Ctrl+LMB click", "focus the lens there"}, {"F", "frame selection (or all)"},
        {"Del / X", "delete selection"}, {"Ctrl+D", "duplicate selection"},
        {"Ctrl+Z / Ctrl+Y", "undo / redo"}, {"Tab", "fly mode"},
        {"WASD, Space/Ctrl (E/Q)", "fly: move, up/down"}, {"Shift", "fly faster"},
        {"Arrows / RMB drag", "fly: look"}, {"P", "pause rendering"}, {"F1", "hide panels"},
        {"F12", "screenshot (PNG + EXR)"}, {"Ctrl+O / Ctrl+S", "open / save (.json)"},
        {"Esc", "leave fly mode, deselect, or quit"},
        {"Drop .gltf .glb .obj .json .scn", "add to or replace the scene"}, {"Drop .hdr / .exr", "environment map"},
    };
    if (ImGui::BeginTable("keys", 2)) {
        for (const auto& r : rows) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(r[0]);
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(r[1]);
        }
        ImGui::EndTable();
    }
    ImGui::End();
}

}  // namespace ptcr::ui
