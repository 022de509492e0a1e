#pragma once
// The render controller's worker thread (ui/render_controller.h), as a small state machine.
//
// Each turn of run() takes the newest request and denoise settings and acts on the difference
// with what is running:
//   a new request     stop the session (its image stays on screen); bake when the scene
//                     version or BVH use changed (then look again: the request may have moved
//                     on while baking); else continue the stopped accumulation when only limits,
//                     pause or threads changed, or restart from zero with the preview stages.
//   Preview (stage k) a quick 1/N-resolution pass (N = preview_divisor, then N/4, ...); when it
//                     ends, the next stage starts.
//   Refining          the full resolution refines until the session reports a StopReason
//                     (renderer/session/render_session.h); each pass adds a noise-history point
//                     and, on the doubling schedule, a denoise job.
//   Stopped           nothing runs (finished, paused, no scene or an empty view) until the next
//                     request; the last image is denoised if the schedule skipped it.
// Everything the UI reads is published under the controller's mutex; the worker's own state
// below is touched by the worker thread only.
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "ui/render_controller.h"

namespace ptcr::ui {

class RenderController::Worker {
public:
    explicit Worker(RenderController& c);
    /// Runs until the controller quits.
    void run();

private:
    using Clock = std::chrono::steady_clock;
    enum class Phase { Stopped, Preview, Refining };
    Phase phase() const;
    bool final_stage() const { return stage_ >= 0 && stage_ + 1 == static_cast<int>(divisors_.size()); }
    bool denoise_on() const;

    /// Waits for a change (or 5 ms); false when the controller quits.
    bool wait_for_change(uint64_t& dn_serial, ViewDenoiseSettings& dn_now);
    /// A new request: bakes (returns false: look again) or (re)starts rendering.
    bool apply_request();
    void bake();
    void start_render();
    void reset_accumulation();
    void apply_denoise_settings(uint64_t dn_serial, const ViewDenoiseSettings& dn_now);
    /// Publishes the session's newest pass and stats; moves to the next stage or stops.
    void poll_session();
    void publish_pass(bool running, double session_seconds);
    void publish_result_and_idle();

    void stop_session();
    void start_stage(int s, bool resume);
    void submit_denoise();
    /// Publishes `film` as the displayed image (call under the controller's mutex).
    void show(std::shared_ptr<const FilmSnapshot> film, bool preview, bool denoised);

    RenderController& c_;
    DenoiseWorker denoiser_;
    Request req_;
    std::unique_ptr<RenderSession> session_;
    std::shared_ptr<const RenderScene> scene_;
    uint64_t scene_version_ = 0;
    bool scene_bvh_ = true;
    std::vector<int> divisors_;  ///< resolution divisors of the stages; the last is 1
    int stage_ = -1;             ///< index into divisors_; -1: none started
    uint64_t active_serial_ = ~uint64_t(0), active_content_ = ~uint64_t(0);
    uint64_t shown_passes_ = 0;
    Clock::time_point restart_time_ = Clock::now();
    bool first_shown_ = false;
    bool render_done_ = false;   ///< nothing to render for the current request (Stopped)

    // The accumulation of the current content, carried over sessions that continue it.
    struct Carried {
        uint64_t passes = 0, rays = 0, invalid = 0;
        double seconds = 0.0;
    } carried_;
    Film resume_film_;           ///< the stopped full-resolution session's film
    bool resumable_ = false;
    std::shared_ptr<const FilmSnapshot> raw_;  ///< the newest full-resolution raw image
    std::vector<NoiseSample> history_;

    // Denoising: what was last sent to the denoiser, and the identity of the current render
    // (results of an older one are dropped).
    ViewDenoiseSettings dn_;
    uint64_t dn_seen_ = ~uint64_t(0);
    uint64_t render_tag_ = 0;
    const FilmSnapshot* dn_submitted_ = nullptr;
    uint64_t next_denoise_spp_ = 1;
    bool denoise_shown_ = false;
};

}  // namespace ptcr::ui
