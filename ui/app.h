#pragma once
// The viewer application: window, main loop, document, render controller, camera and panels.
// Split over app.cpp (setup, frame loop, display), app_input.cpp (mouse, keyboard, picking,
// dragging), app_menu.cpp (menu bar, dialogs, loading, saving, drops) and the panels_*.cpp.
#include <chrono>
#include <deque>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/editor/document.h"
#include "engine/scene_loader.h"
#include "renderer/image/image_io.h"
#include "ui/camera_controller.h"
#include "ui/file_dialog.h"
#include "ui/gl_display.h"
#include "ui/render_controller.h"
#include "ui/scene_version.h"
#include "ui/selection_mask.h"
#include "ui/viewer.h"

struct GLFWwindow;

namespace ptcr::ui {

/// Frame timings of the UI thread (milliseconds).
struct FrameTimes {
    std::deque<float> work_ms;   ///< CPU time of a frame before the swap, excluding the cap's sleep
    std::deque<float> frame_ms;  ///< time between frames
    std::vector<float> all_work_ms;  ///< every frame of the run, for the exit summary
    void add(float work, float frame);
    /// "mean M ms, median P50, 95% P95, max X" over every frame of the run.
    std::string summary() const;
    float mean(const std::deque<float>& v) const;
    float max(const std::deque<float>& v) const;
};

struct Panels {
    bool render = true, camera = false, display = true, stats = true;
    bool outline = true, inspector = true, material = false, lights = false, environment = false;
    bool help = false;
    bool all_hidden = false;  ///< F1
};

/// A loaded scene plus, for Replace, the copy the renderer bakes (made on the loading thread:
/// copying an 871k-triangle mesh takes a noticeable time).
struct LoadedScene {
    LoadResult result;
    std::shared_ptr<const SceneDesc> render_copy;
};

/// A background load (scene or environment map).
struct LoadJob {
    enum class Mode { Replace, Import, Environment };
    Mode mode = Mode::Replace;
    std::string path;
    std::future<LoadedScene> scene;
    std::future<ImageLoadResult> image;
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
        fb_w_ = w;
        fb_h_ = h;
    }
    void on_window_size(int w, int h) {
        win_w_ = w;
        win_h_ = h;
    }
    void on_key(int key, int mods) { key_presses_.push_back({key, mods}); }

private:
    bool init(std::string* error);
    void frame();
    void sync_render();
    void draw_overlay();
    void update_outline();

    // app_input.cpp
    void handle_mouse();
    void handle_keys();
    void fly_step(double dt);
    std::optional<SurfaceInteraction> pick(double px, double py, Ray* ray_out = nullptr) const;
    void frame_selection();
    void autofocus();

    // app_menu.cpp
    void draw_menu();
    void draw_modals();
    /// Starts loading `path` in the background, or queues it behind the running load.
    void start_load(const std::string& path, LoadJob::Mode mode);
    /// The drop dialog's answer for pending_drops_: Import adds them all; Replace replaces the
    /// scene with the first and adds the others.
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

    // panels_render.cpp / panels_view.cpp
    void panel_render();
    void panel_stats();
    void panel_camera();
    void panel_display();
    void panel_denoise();  ///< panels_render.cpp: the Display panel's denoise section
    void panel_help();
    void panel_scene();
    void panel_messages();

    void message(const std::string& text, bool error = false);

    ViewerOptions opt_;
    GLFWwindow* window_ = nullptr;
    std::unique_ptr<Document> doc_;
    RenderController ctrl_;
    CameraController cam_;
    std::unique_ptr<GlDisplay> display_;
    DisplaySettings disp_;
    ViewRenderSettings rs_;
    float resolution_scale_ = 1.0f;
    bool paused_ = false;
    int fps_cap_ = 60;
    bool autofocus_ = false;
    bool fly_mode_ = false;
    bool fly_collide_ = true;
    bool show_outline_ = true;
    SelectionMask mask_{5};  ///< the selection outline's mask, traced off the UI thread
    std::shared_ptr<const SelectionMaskImage> outline_mask_;  ///< uploaded to display_
    CameraDesc outline_camera_;  ///< the view last seen by update_outline, and since when
    std::chrono::steady_clock::time_point outline_camera_changed_;
    Panels panels_;

    uint64_t seen_version_ = ~uint64_t(0);
    uint64_t doc_generation_ = 0;  ///< documents opened so far (SceneVersion::generation)
    bool scene_dirty_ = false;  ///< the document changed since the scene was last sent
    uint64_t shown_serial_ = 0;
    bool shown_preview_ = false;
    CameraDesc sent_camera_;
    bool camera_sent_ = false;
    int fb_w_ = 0, fb_h_ = 0, win_w_ = 0, win_h_ = 0;
    FrameTimes times_;
    uint64_t frames_ = 0;
    std::chrono::steady_clock::time_point t_start_, t_last_frame_, t_frame_begin_, t_prev_frame_start_;
    double frame_dt_ = 0.0;  ///< seconds between the starts of the last two frames

    // Mouse state.
    enum class Drag { None, Pending, Orbit, Pan, Move, Look };
    Drag drag_ = Drag::None;
    int drag_button_ = -1;
    double press_x_ = 0, press_y_ = 0, last_x_ = 0, last_y_ = 0;
    Mat4d drag_start_transform_{1.0};
    Vec3d drag_pivot_{0.0};
    bool drag_moved_object_ = false;
    double scroll_ = 0.0;
    struct KeyPress {
        int key, mods;
    };
    std::vector<KeyPress> key_presses_;  ///< since the last frame

    // Files and dialogs.
    std::optional<LoadJob> load_;
    std::deque<std::pair<std::string, LoadJob::Mode>> queued_loads_;  ///< behind load_
    bool startup_done_ = false;  ///< run_startup_actions ran
    bool select_done_ = false;   ///< --select applied (after the drops loaded)
    std::vector<std::string> pending_drops_;      ///< scene files waiting for "add or replace"
    std::vector<std::string> pending_env_drops_;  ///< maps dropped with them (load after them)
    bool ask_drop_mode_ = false;
    bool drop_dialog_open_ = false;
    FileDialog file_dialog_;
    enum class DialogPurpose { None, Open, Import, SaveAs, Environment };
    DialogPurpose dialog_purpose_ = DialogPurpose::None;
    bool ask_quit_ = false;
    bool quit_ = false;
    bool initial_load_ = false;  ///< the scene given on the command line is loading
    int exit_code_ = 0;
    std::vector<std::pair<std::string, bool>> messages_;  ///< text, is_error
    std::chrono::steady_clock::time_point last_message_time_;
    bool unread_error_ = false;
    std::string last_screenshot_;
};

}  // namespace ptcr::ui
