#pragma once
// Render control for the viewer, free of GL: it owns a worker thread that turns the latest
// requested state (scene version, camera, resolution, settings) into images. A new scene
// version is baked on the worker while the old image stays on screen; any change cancels the
// running session, renders a low-resolution preview at once, then refines at full resolution.
// The UI thread only posts requests and picks up finished snapshots: it never waits for a
// bake or a render pass.
//
// Changes that leave the image's content alone (pause, the spp, time and noise limits, samples
// per pass, threads) continue the same accumulation instead of restarting it. Each completed
// full-resolution pass adds a point (time, spp, noise estimate) to the noise history. With
// denoising on, a denoise worker filters the accumulated image on a doubling spp schedule and
// when the render stops, and again whenever the denoise settings change; the denoised snapshot
// is then the one displayed.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"
#include "renderer/session/film.h"
#include "renderer/integrator/integrator.h"
#include "renderer/session/render_session.h"
#include "renderer/scene/render_scene.h"
#include "ui/denoise_worker.h"

namespace ptcr::ui {

/// What the render panel edits. Changing the integrator, seed, BVH use (re-bakes) or adaptive
/// sampling restarts rendering; the limits, samples per pass and threads continue it.
struct ViewRenderSettings {
    uint32_t max_pass_spp = 16;   ///< samples per pass (passes grow 1, 2, 4... up to this)
    uint64_t max_spp = 0;         ///< stop at this many samples per pixel; 0 = no limit
    double max_seconds = 0.0;     ///< stop after this long (rendering time); 0 = no limit
    double target_noise = 0.0;    ///< stop once relative_standard_error <= this (0.01 = 1 %); 0 = off
    int threads = 0;              ///< 0 = all cores
    IntegratorSettings integrator;
    bool use_bvh = true;
    bool adaptive = false;        ///< adaptive sampling (renderer/session/adaptive.h)
    uint64_t seed = 0;
    int preview_divisor = 8;      ///< the first preview renders at 1/N resolution, then 1/(N/4)...
    uint64_t preview_spp = 2;     ///< samples per pixel of the first preview
    bool operator==(const ViewRenderSettings&) const = default;
};

/// False when a change from `a` to `b` changes what the accumulated image converges to (or how
/// its samples are drawn): the integrator, BVH use, seed or adaptive sampling. Such a change
/// restarts rendering; any other continues the accumulation.
bool same_content(const ViewRenderSettings& a, const ViewRenderSettings& b);

/// The image on screen: the newest completed pass of the current (or last) render.
struct DisplayImage {
    std::shared_ptr<const FilmSnapshot> film;  ///< may be smaller than the view (preview)
    uint64_t serial = 0;          ///< changes whenever a new snapshot is published
    bool preview = false;         ///< a low-resolution preview stage
    uint64_t scene_version = 0;   ///< the scene version it shows
    uint64_t request = 0;         ///< request() serial it was rendered for
    bool denoised = false;        ///< the denoised snapshot of the accumulated image
};


/// One point of the noise history: after a completed full-resolution pass.
struct NoiseSample {
    double seconds = 0.0;  ///< rendering time of the accumulation so far
    double spp = 0.0;      ///< mean samples per pixel
    double error = 0.0;    ///< relative_standard_error of the image after the pass
};

struct RenderStats {
    uint64_t spp = 0;              ///< samples per pixel of the shown image
    uint64_t passes = 0;
    double seconds = 0.0;          ///< elapsed time of the full-resolution stage
    double mrays_per_s = 0.0;
    uint64_t invalid_samples = 0;
    double relative_error = 0.0;   ///< relative_standard_error of the newest raw image
    double first_image_ms = 0.0;   ///< from the last restart to the first image shown
    double last_bake_seconds = 0.0;
    bool baking = false;
    bool rendering = false;        ///< a session is running
    bool finished = false;         ///< reached a limit (stop_reason says which)
    bool paused = false;
    StopReason stop_reason = StopReason::None;  ///< why the last full-resolution render stopped
    int width = 0, height = 0;     ///< full-resolution size
    uint64_t restarts = 0;         ///< renders started from zero (continuing one is not a restart)
    uint64_t continues = 0;        ///< renders continued from the accumulated image
    uint64_t bakes = 0;
    uint64_t denoised_spp = 0;     ///< spp of the denoised image shown; 0 = the raw image is shown
    uint64_t denoise_runs = 0;
    double denoise_seconds = 0.0;  ///< the last denoise (the filter)
    bool denoising = false;        ///< a denoise job is queued or running
};

class RenderController {
public:
    /// `worker_nice` > 0 lowers the priority of baking and rendering threads (Linux nice).
    explicit RenderController(int worker_nice = 0);
    ~RenderController();
    RenderController(const RenderController&) = delete;
    RenderController& operator=(const RenderController&) = delete;

    /// A new scene (by version: the same version is not baked again). `edit_object`: the
    /// selected object, kept out of the flat geometry at the next bake so that moving it
    /// re-bakes only the top level (BakeOptions::keep_instanced).
    void set_scene(std::shared_ptr<const SceneDesc> scene, uint64_t version, int edit_object = -1);
    void set_camera(const CameraDesc& camera);
    void set_resolution(int width, int height);
    void set_settings(const ViewRenderSettings& settings);
    /// Pausing cancels the session and keeps its image and accumulation; resuming continues it.
    void set_paused(bool paused);
    /// Denoising of the displayed image; never restarts rendering.
    void set_denoise(const ViewDenoiseSettings& settings);
    ViewDenoiseSettings denoise_settings() const;

    DisplayImage image() const;
    /// Serial of the latest request (every set_* call that changed something bumps it).
    uint64_t request() const;
    RenderStats stats() const;
    /// (time, spp, noise) after each completed full-resolution pass since the last restart,
    /// oldest first (passes shorter than the worker's 5 ms poll may share a point; thinned to
    /// at most kMaxHistory points, keeping the newest).
    std::vector<NoiseSample> noise_history() const;
    static constexpr size_t kMaxHistory = 512;
    /// The most recently baked scene (for picking), and the version it was baked from.
    std::shared_ptr<const RenderScene> baked_scene(uint64_t* version = nullptr) const;
    /// True while a posted scene version has not been baked yet.
    bool bake_pending() const;
    /// Diagnostics of the last bake (warnings, or the errors that kept the old scene).
    Diagnostics bake_diagnostics() const;
    /// True when the controller has nothing left to do for the current request (bake done,
    /// full-resolution session finished or paused). For tests and --exit-after.
    bool idle() const;

private:
    struct Request {
        std::shared_ptr<const SceneDesc> scene;
        uint64_t scene_version = 0;
        int edit_object = -1;  ///< BakeOptions::keep_instanced
        CameraDesc camera;
        int width = 0, height = 0;
        ViewRenderSettings settings;
        bool paused = false;
        uint64_t serial = 0;   ///< bumped on every change
        uint64_t content = 0;  ///< bumped on changes of what the image shows (not limits, pause)
    };

    class Worker;  ///< the worker thread's state machine (ui/render_worker.h)
    void post(const std::function<void(Request&)>& change, bool content = true);
    void worker_loop();

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    Request request_;
    bool quit_ = false;

    // Published by the worker, read by the UI (under mutex_).
    DisplayImage image_;
    RenderStats stats_;
    std::shared_ptr<const RenderScene> baked_;
    uint64_t baked_version_ = 0;
    Diagnostics bake_diag_;
    std::vector<NoiseSample> history_;
    bool idle_ = false;
    ViewDenoiseSettings denoise_;
    uint64_t denoise_serial_ = 0;

    int worker_nice_ = 0;
    std::thread thread_;
};

/// The viewer's noise estimate of a film: estimate_noise(film).rel_noise (renderer/
/// error_metrics.h), the RMS over pixels of each pixel's standard error relative to its
/// luminance, sqrt(mean(var / (lum² + 0.01))): the same figure as `ptcr render --noise-target`.
double relative_standard_error(const FilmSnapshot& film);

}  // namespace ptcr::ui
