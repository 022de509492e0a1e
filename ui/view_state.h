#pragma once
// What the viewer's render, camera and display panels edit besides the camera and the
// document, and which windows are shown: plain data owned by App (ui/app.h), edited by the
// panels (ui/panels/view_panels.h) and sent to the render controller every frame by
// App::sync_render (ui/app.cpp). GL-free and ImGui-free (ptcr_view_core).
#include "renderer/image/image_io.h"
#include "ui/render_controller.h"

namespace ptcr::ui {

/// Which windows are shown (the View menu and the windows' close buttons).
struct Panels {
    bool render = true, camera = false, display = true, stats = true;
    bool outline = true, inspector = true, material = false, lights = false, environment = false;
    bool help = false;
    bool all_hidden = false;  ///< F1
};

struct ViewState {
    ViewRenderSettings rs;          ///< the render settings (Render panel)
    DisplaySettings disp;           ///< exposure, tone mapping, dither: shader uniforms only
    float resolution_scale = 1.0f;  ///< render size / framebuffer size (clamped to [0.05, 2] when sent)
    bool paused = false;            ///< P
    int fps_cap = 60;               ///< UI frames per second; 0: no cap
    bool autofocus = false;         ///< every frame, focus the lens on what the view's centre shows
    bool fly_mode = false;          ///< Tab
    bool fly_collide = true;        ///< fly mode stops short of surfaces
    bool show_outline = true;       ///< the selection outline (View menu)
    Panels panels;
};

/// What the render controller does when the view state goes from `before` to `after`.
enum class RenderChange {
    None,       ///< nothing it is sent changed (display settings, windows, frame-rate cap, fly mode)
    Continues,  ///< only limits, samples per pass, threads, preview settings or pause: the same image goes on
    Restarts,   ///< the integrator, seed, BVH use, adaptive sampling or resolution scale: from zero
};
const char* render_change_name(RenderChange c);

/// The controller's rule (RenderController::set_settings, ui/render_controller.cpp: a change of
/// what the image converges to restarts, anything else it is sent continues). A resolution-scale
/// change restarts only once the rounded render size changes; it is counted as a restart here.
RenderChange render_change(const ViewState& before, const ViewState& after);

}  // namespace ptcr::ui
