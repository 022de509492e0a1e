#pragma once
// The viewer's own panels (Dear ImGui): render settings, statistics, camera, display, the
// controls help and the messages, and the layout of the scene panels (scene_panels.h). Free
// functions over plain state (ui/view_state.h, ui/camera_controller.h, ui/message_log.h): no
// App, no window, no GL, so tests draw them on a headless ImGui context
// (tests/ui/test_view_panels.cpp). Call them between ImGui::NewFrame and ImGui::Render.
// Each places and sizes its window on first use only (ImGuiCond_FirstUseEver) and clears its
// ViewState::panels flag when the window is closed; the caller decides whether to call it (App
// calls each one while its flag is set). What a panel cannot do itself it returns as actions.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "engine/editor/document.h"
#include "ui/camera_controller.h"
#include "ui/denoise_worker.h"
#include "ui/frame_times.h"
#include "ui/message_log.h"
#include "ui/render_controller.h"
#include "ui/view_state.h"

namespace ptcr::ui {

/// "Render": pause, sampling, limits, bounces, sampler, debug view and (in a collapsing
/// header) threads, resolution scale, frame-rate cap, seed, BVH, preview size. Edits `view`
/// only (its render settings, pause, resolution scale, frame-rate cap); returns what the
/// controller will do with the change (ui/view_state.h: a new limit continues the image).
RenderChange render_panel(ViewState& view);

/// Counts of the baked scene, for the Statistics panel.
struct BakedSceneCounts {
    size_t triangles = 0, spheres = 0, lights = 0;
};

/// What the Statistics panel shows: read, never changed.
struct StatsInputs {
    RenderStats render;                     ///< RenderController::stats()
    std::vector<NoiseSample> noise;         ///< RenderController::noise_history()
    std::optional<BakedSceneCounts> baked;  ///< of RenderController::baked_scene(), if any
    bool shown_preview = false;             ///< the image on screen is a preview stage
    double target_noise = 0.0;              ///< ViewRenderSettings::target_noise (0: none)
};

/// "Statistics": UI frame times, size, spp, passes, Mrays/s, invalid samples, the noise
/// estimate and the time to the target, the noise-against-time plot, the image shown (raw or
/// denoised), the state ("finished (" + stop_reason_name + ")" once a limit is reached), the
/// bake time and the baked scene's counts.
void stats_panel(const StatsInputs& in, const FrameTimes& times, bool* open);

/// What the Camera panel asks of the viewer (it has no document or window size).
struct CameraPanelActions {
    bool scene_camera = false;  ///< "Scene camera": look through the scene's first camera
    bool frame_all = false;     ///< "Frame all": fit the whole scene in the view
};

/// "Camera": field of view, lens (f-stop, focus distance), autofocus, fly speed, fly mode and
/// collision, and the eye and target. Edits `cam` and the view's autofocus and fly flags.
/// Drawing alone changes nothing (a focus distance of 0, "the orbit distance", stays 0).
CameraPanelActions camera_panel(CameraController& cam, ViewState& view);

/// "Display": exposure, tone mapping, dither, and the denoiser (mode, strength, edge weights).
/// Edits `view.disp` and `denoise` only, never what the renderer is sent (so display changes
/// never restart rendering); reads the debug view (shown raw). Returns true when `denoise`
/// changed (the caller passes it on to RenderController::set_denoise).
bool display_panel(ViewState& view, ViewDenoiseSettings& denoise);

/// "Controls": the mouse and keyboard controls.
void help_panel(bool* open);

/// "Messages", while MessageLog::visible(loading, now): the messages, errors in red, "loading
/// PATH ..." while `loading` (a path) is given; Dismiss empties the log. Returns whether the
/// window was drawn.
bool messages_panel(MessageLog& log, const std::string* loading, MessageLog::Clock::time_point now);

/// What the outline asks of the viewer (OutlineActions' outputs).
struct ScenePanelActions {
    int view_camera = -1;          ///< look through this scene camera (may be out of range)
    bool frame_selection = false;  ///< frame the selection
};

/// The scene panels whose `panels` flag is set, placed in the viewer's layout on first use
/// (outline and inspector on the left, material, lights and environment beside them). `view`
/// and `view_aspect` are the viewer's camera and window aspect (new primitives go in front of it).
ScenePanelActions scene_panels(Document& doc, Panels& panels, const CameraDesc& view, double view_aspect);

}  // namespace ptcr::ui
