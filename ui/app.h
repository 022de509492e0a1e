#pragma once
// The viewer application: the window, the main loop and the objects the frame ties together
// (document, render controller, camera, GL display). The state is grouped by concern in
// plain structs, each with its own header where it has behaviour:
//   - ViewState, Panels (ui/view_state.h): what the render, camera and display panels edit;
//   - FrameClock, FrameTimes (ui/frame_times.h): the loop's clock and the UI frame times;
//   - MessageLog (ui/message_log.h): messages, when the Messages window shows them;
//   - DragState, InputQueue (ui/app_input.h): mouse drags, queued scroll and key presses;
//   - LoadState, DialogState (ui/app_menu.h): background loads and their queue, the dialogs;
//   - RenderSync, OutlineState, WindowSize (below): what was sent to the renderer and shown.
// The panels are free functions over that state (ui/panels/view_panels.h, scene_panels.h; no
// App, no GL), which App calls and whose actions it carries out. App's code: app.cpp (setup,
// frame loop, render sync, outline, overlay), app_input.cpp (mouse, keyboard, picking,
// dragging), app_menu.cpp (menu bar, dialogs, loading, saving, drops), app_panels.cpp (which
// panels are drawn, with what, and their actions).
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "engine/editor/document.h"
#include "ui/app_input.h"
#include "ui/app_menu.h"
#include "ui/camera_controller.h"
#include "ui/frame_times.h"
#include "ui/gl_display.h"
#include "ui/message_log.h"
#include "ui/render_controller.h"
#include "ui/scene_version.h"
#include "ui/selection_mask.h"
#include "ui/view_state.h"
#include "ui/viewer.h"

struct GLFWwindow;

namespace ptcr::ui {

/// The window's sizes, from GLFW's callbacks (querying them each frame is an X round trip).
struct WindowSize {
    int fb_w = 0, fb_h = 0;    ///< framebuffer pixels (render and GL)
    int win_w = 0, win_h = 0;  ///< window coordinates (mouse, ImGui)
    /// win_w / win_h, or `fallback` while the height is 0.
    double aspect(double fallback) const { return win_h > 0 ? double(win_w) / double(win_h) : fallback; }
};

/// What the render controller was last sent, and which of its images is on screen.
struct RenderSync {
    uint64_t seen_version = ~uint64_t(0);  ///< the document version last looked at (~0: none yet)
    uint64_t doc_generation = 0;           ///< documents opened so far (SceneVersion::generation)
    bool scene_dirty = false;              ///< the document changed since the scene was last sent
    uint64_t shown_serial = 0;             ///< DisplayImage::serial uploaded to the display
    bool shown_preview = false;            ///< that image is a preview stage
    CameraDesc sent_camera;
    bool camera_sent = false;
};

/// The selection outline: its mask, traced off the UI thread, and the view it follows.
struct OutlineState {
    SelectionMask mask{5};
    std::shared_ptr<const SelectionMaskImage> shown;  ///< uploaded to the display
    CameraDesc camera;  ///< the view last seen by update_outline, and since when
    std::chrono::steady_clock::time_point camera_changed;
};

class App {
public:
    explicit App(const ViewerOptions& opt);
    ~App();
    int run();

    // Input callbacks (app_input.cpp).
    void on_scroll(double dy);
    void on_drop(int count, const char** paths);
    void on_framebuffer_size(int w, int h) {
        size_.fb_w = w;
        size_.fb_h = h;
    }
    void on_window_size(int w, int h) {
        size_.win_w = w;
        size_.win_h = h;
    }
    void on_key(int key, int mods) { input_.key_presses.push_back({key, mods}); }

private:
    Failure init();
    void frame();
    void sync_render();
    void draw_overlay();
    void update_outline();

    // app_input.cpp
    void handle_mouse();
    void press_mouse(double mx, double my);
    void release_click(double mx, double my, bool ctrl);
    void handle_keys();
    void fly_step(double dt);
    std::optional<SurfaceInteraction> pick(double px, double py, Ray* ray_out = nullptr) const;
    void frame_selection();
    void frame_all();
    void autofocus();

    // app_menu.cpp
    void draw_menu();
    void draw_modals();
    /// Starts loading `path` in the background, or queues it behind the running load.
    void start_load(const std::string& path, LoadJob::Mode mode);
    /// The drop dialog's answer for the pending drops: Import adds them all; Replace replaces
    /// the scene with the first and adds the others.
    void answer_drop(LoadJob::Mode mode);
    /// After the first load: the command line's --drop files and --select (tests, scripts).
    void run_startup_actions();
    void poll_load();
    void start_queued_load();
    /// Places (and, when far out of scale, sizes) a model about to be imported; see app_menu.cpp.
    std::string fit_import(SceneDesc& model) const;
    /// `render_copy`, when given, is an identical copy of `scene` to bake (saves a copy here).
    void replace_document(SceneDesc scene, const std::string& path,
                          std::shared_ptr<const SceneDesc> render_copy = nullptr);
    void save_as(const std::string& path);
    void screenshot_render();
    void request_quit();

    // app_panels.cpp: the panels of this frame (ui/panels/view_panels.h) and their actions.
    void draw_panels();

    void message(const std::string& text, bool error = false) { messages_.add(text, error); }

    ViewerOptions opt_;
    GLFWwindow* window_ = nullptr;
    WindowSize size_;
    std::unique_ptr<Document> doc_;
    RenderController ctrl_;
    CameraController cam_;
    std::unique_ptr<GlDisplay> display_;
    ViewState view_;
    RenderSync sync_;
    OutlineState outline_;
    FrameClock clock_;
    DragState drag_;
    InputQueue input_;
    LoadState loads_;
    DialogState dialogs_;
    MessageLog messages_;
    bool quit_ = false;
    int exit_code_ = 0;
};

}  // namespace ptcr::ui
