#pragma once
// A Dear ImGui context without a window or GL, for drawing panels in tests: frames, the mouse,
// clicks, the text a frame drew, and where a window is.
#include <imgui.h>

#include <functional>
#include <string>

namespace ptcr::ui::test {

class HeadlessImGui {
public:
    HeadlessImGui() {
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(1600, 1000);
        io.IniFilename = nullptr;
        io.DeltaTime = 1.0f / 60.0f;
        unsigned char* pixels = nullptr;
        int w = 0, h = 0;
        io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);  // builds the font atlas
    }
    ~HeadlessImGui() { ImGui::DestroyContext(); }
    HeadlessImGui(const HeadlessImGui&) = delete;
    HeadlessImGui& operator=(const HeadlessImGui&) = delete;

    void frame(const std::function<void()>& draw) {
        ImGui::NewFrame();
        draw();
        ImGui::Render();
    }
    void mouse(float x, float y, bool down) {
        ImGuiIO& io = ImGui::GetIO();
        io.MousePos = ImVec2(x, y);
        io.MouseDown[0] = down;
    }
    /// A left click at (x, y): a frame hovering, one pressed, one released, one more to settle.
    void click(float x, float y, const std::function<void()>& draw) {
        mouse(x, y, false);
        frame(draw);
        mouse(x, y, true);
        frame(draw);
        mouse(x, y, false);
        frame(draw);
        frame(draw);
    }
    /// Every text item drawn in one frame, as ImGui's logging writes it (one line per row).
    /// Logging opens tree nodes and collapsing headers for that frame only.
    std::string frame_text(const std::function<void()>& draw) {
        std::string text;
        ImGuiIO& io = ImGui::GetIO();
        io.ClipboardUserData = &text;
        io.SetClipboardTextFn = [](void* user, const char* t) { *static_cast<std::string*>(user) = t; };
        ImGui::NewFrame();
        ImGui::LogToClipboard();
        draw();
        ImGui::LogFinish();
        ImGui::Render();
        io.SetClipboardTextFn = nullptr;
        io.ClipboardUserData = nullptr;
        return text;
    }
};

/// Where the window `name` is, after it was drawn in the current frame (appending to a window
/// later in the same frame reaches the same window).
struct WindowRect {
    ImVec2 pos, size;
    float content_x = 0.0f;  ///< screen x where its widgets start
};
inline WindowRect window_rect(const char* name) {
    WindowRect r;
    ImGui::Begin(name);
    r.pos = ImGui::GetWindowPos();
    r.size = ImGui::GetWindowSize();
    r.content_x = r.pos.x + ImGui::GetStyle().WindowPadding.x;
    ImGui::End();
    return r;
}

}  // namespace ptcr::ui::test
