// The Camera panel (ui/panels/view_panels.h).
#include <imgui.h>

#include <algorithm>

#include "ui/panels/view_panels.h"

namespace ptcr::ui {

CameraPanelActions camera_panel(CameraController& cam, ViewState& view) {
    CameraPanelActions actions;
    ImGui::SetNextWindowPos(ImVec2(320, 26), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(320, 0), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Camera", &view.panels.camera)) {
        ImGui::End();
        return actions;
    }
    ImGui::PushItemWidth(150);
    float fov = static_cast<float>(cam.vfov_deg);
    if (ImGui::SliderFloat("Vertical FOV", &fov, 5.0f, 120.0f, "%.1f deg")) cam.vfov_deg = fov;
    float fstop = static_cast<float>(cam.fstop);
    if (ImGui::SliderFloat("f-stop", &fstop, 0.0f, 32.0f, fstop > 0 ? "f/%.1f" : "pinhole"))
        cam.fstop = std::max(0.0f, fstop);
    float focus = static_cast<float>(cam.focus_distance > 0 ? cam.focus_distance : cam.distance());
    if (ImGui::DragFloat("Focus distance", &focus, 0.01f * std::max(0.1f, focus), 1e-3f, 1e6f, "%.3f"))
        cam.focus_distance = std::max(1e-3f, focus);
    ImGui::Checkbox("Autofocus", &view.autofocus);
    ImGui::TextDisabled("Ctrl+click: focus on a point");
    float speed = static_cast<float>(cam.fly_speed);
    if (ImGui::DragFloat("Fly speed", &speed, 0.01f * std::max(0.1f, speed), 1e-3f, 1e5f, "%.2f /s"))
        cam.fly_speed = speed;
    ImGui::Checkbox("Fly mode (Tab)", &view.fly_mode);
    ImGui::SameLine();
    ImGui::Checkbox("Collide", &view.fly_collide);
    actions.scene_camera = ImGui::Button("Scene camera");
    ImGui::SameLine();
    actions.frame_all = ImGui::Button("Frame all");
    const Vec3d e = cam.eye(), t = cam.target();
    ImGui::TextDisabled("eye %.2f %.2f %.2f", e.x, e.y, e.z);
    ImGui::TextDisabled("target %.2f %.2f %.2f", t.x, t.y, t.z);
    ImGui::PopItemWidth();
    ImGui::End();
    return actions;
}

}  // namespace ptcr::ui
