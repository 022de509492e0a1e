// Panels: camera, display, controls help, scene list and messages.
#include <imgui.h>

#include <algorithm>

#include "engine/editor/manipulate.h"
#include "ui/app.h"
#include "ui/panels/scene_panels.h"

namespace ptcr::ui {

namespace {
const char* kToneMaps[] = {"None (clamp)", "Reinhard", "ACES fitted", "Khronos PBR Neutral", "AgX"};
}

void App::panel_camera() {
    ImGui::SetNextWindowPos(ImVec2(320, 26), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(320, 0), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Camera", &panels_.camera)) {
        ImGui::End();
        return;
    }
    ImGui::PushItemWidth(150);
    float fov = static_cast<float>(cam_.vfov_deg);
    if (ImGui::SliderFloat("Vertical FOV", &fov, 5.0f, 120.0f, "%.1f deg")) cam_.vfov_deg = fov;
    float fstop = static_cast<float>(cam_.fstop);
    if (ImGui::SliderFloat("f-stop", &fstop, 0.0f, 32.0f, fstop > 0 ? "f/%.1f" : "pinhole"))
        cam_.fstop = std::max(0.0f, fstop);
    float focus = static_cast<float>(cam_.focus_distance > 0 ? cam_.focus_distance : cam_.distance());
    if (ImGui::DragFloat("Focus distance", &focus, 0.01f * std::max(0.1f, focus), 1e-3f, 1e6f, "%.3f"))
        cam_.focus_distance = std::max(1e-3f, focus);
    ImGui::Checkbox("Autofocus", &autofocus_);
    ImGui::TextDisabled("Ctrl+click: focus on a point");
    float speed = static_cast<float>(cam_.fly_speed);
    if (ImGui::DragFloat("Fly speed", &speed, 0.01f * std::max(0.1f, speed), 1e-3f, 1e5f, "%.2f /s"))
        cam_.fly_speed = speed;
    ImGui::Checkbox("Fly mode (Tab)", &fly_mode_);
    ImGui::SameLine();
    ImGui::Checkbox("Collide", &fly_collide_);
    if (ImGui::Button("Scene camera") && !doc_->scene().cameras.empty()) cam_.reset(doc_->scene().cameras.front());
    ImGui::SameLine();
    if (ImGui::Button("Frame all")) {
        Aabb3d b = scene_world_bounds(doc_->scene());
        if (!b.empty()) cam_.frame(b.lo, b.hi, win_h_ > 0 ? double(win_w_) / double(win_h_) : 1.0);
    }
    const Vec3d e = cam_.eye(), t = cam_.target();
    ImGui::TextDisabled("eye %.2f %.2f %.2f", e.x, e.y, e.z);
    ImGui::TextDisabled("target %.2f %.2f %.2f", t.x, t.y, t.z);
    ImGui::PopItemWidth();
    ImGui::End();
}

void App::panel_display() {
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 330, 270), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(320, 224), ImGuiCond_FirstUseEver);  // room for the denoiser's controls
    if (!ImGui::Begin("Display", &panels_.display)) {
        ImGui::End();
        return;
    }
    ImGui::PushItemWidth(150);
    ImGui::SliderFloat("Exposure (EV)", &disp_.exposure_ev, -10.0f, 10.0f, "%+.2f");
    int tm = static_cast<int>(disp_.tonemap);
    if (ImGui::Combo("Tone mapping", &tm, kToneMaps, IM_ARRAYSIZE(kToneMaps))) disp_.tonemap = static_cast<ToneMap>(tm);
    ImGui::Checkbox("Dither", &disp_.dither);
    ImGui::TextDisabled("Display changes never restart rendering.");
    panel_denoise();
    ImGui::PopItemWidth();
    ImGui::End();
}

void App::panel_help() {
    ImGui::SetNextWindowPos(ImVec2(330, 60), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Controls", &panels_.help, ImGuiWindowFlags_AlwaysAutoResize)) {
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

void App::panel_scene() {
    // The scene panels (ui/panels/, the editor's): they edit the document through edit steps,
    // and sync_render() picks the changes up from Document::version().
    // Their windows get a place in the layout here, on first use: left column, then beside it.
    const ImGuiIO& io = ImGui::GetIO();
    auto place = [&](float x, float y, float w, float h) {
        ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(w, std::min(h, io.DisplaySize.y - y - 10)), ImGuiCond_FirstUseEver);
    };
    if (panels_.outline) {
        place(10, 26, 300, 250);
        // New primitives go in front of the view the user is looking through, not the file's camera.
        const CameraDesc view = cam_.camera();
        OutlineActions actions;
        actions.view = &view;
        actions.view_aspect = win_h_ > 0 ? double(win_w_) / double(win_h_) : 0.0;
        draw_outline_panel(*doc_, &panels_.outline, &actions);
        if (actions.view_camera >= 0 && actions.view_camera < static_cast<int>(doc_->scene().cameras.size()))
            cam_.reset(doc_->scene().cameras[static_cast<size_t>(actions.view_camera)]);
        if (actions.frame_selection) frame_selection();
    }
    if (panels_.inspector) {
        place(10, 284, 300, 340);
        draw_inspector_panel(*doc_, &panels_.inspector);
    }
    if (panels_.material) {
        place(320, 26, 340, 560);
        draw_material_panel(*doc_, &panels_.material);
    }
    if (panels_.lights) {
        place(670, 26, 300, 400);
        draw_lights_panel(*doc_, &panels_.lights);
    }
    if (panels_.environment) {
        place(670, 26, 300, 420);
        draw_environment_panel(*doc_, &panels_.environment);
    }
}

void App::panel_messages() {
    // Shown while loading, for a few seconds after a message, and until errors are dismissed.
    const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_message_time_).count();
    if (messages_.empty() || (!load_ && !unread_error_ && age > 6.0)) return;
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(330, io.DisplaySize.y - 130), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(600, 110), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Messages")) {
        ImGui::End();
        return;
    }
    if (load_) ImGui::TextColored(ImVec4(0.5f, 0.8f, 1, 1), "loading %s ...", load_->path.c_str());
    for (const auto& [text, error] : messages_) {
        if (error) ImGui::TextColored(ImVec4(1, 0.45f, 0.45f, 1), "%s", text.c_str());
        else ImGui::TextUnformatted(text.c_str());
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
    if (ImGui::Button("Dismiss")) {
        messages_.clear();
        unread_error_ = false;
    }
    ImGui::End();
}

}  // namespace ptcr::ui
