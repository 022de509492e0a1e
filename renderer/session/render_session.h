#pragma once
// A progressive render session: passes of growing sample counts over the whole image, run on
// a worker thread with an OpenMP team. It can be cancelled within milliseconds and publishes a
// snapshot of the film after every pass, which any thread may copy without racing the workers.
// A session can continue the film of an earlier one (take_film()): each pixel keeps its samples
// and goes on with its own sample sequence, so pausing and resuming gives the same image as one
// uninterrupted session.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "renderer/session/adaptive.h"
#include "renderer/integrator/camera.h"
#include "renderer/session/film.h"
#include "renderer/integrator/integrator.h"
#include "renderer/scene/render_scene.h"

namespace ptcr {

struct RenderSettings {
    int width = 960, height = 720;
    uint64_t spp = 64;          ///< samples per pixel to reach; 0 = no limit
    double time_limit = 0.0;    ///< seconds; 0 = no limit. Stops at a pass boundary.
    uint64_t seed = 0;
    int threads = 0;            ///< 0 = all hardware threads
    int tile_size = 16;
    uint32_t max_pass_spp = 64; ///< passes double in size up to this
    IntegratorSettings integrator;
    AdaptiveSettings adaptive;  ///< adaptive sampling (renderer/session/adaptive.h); off by default
    /// Stop at a pass boundary once the estimated relative noise (estimate_noise().rel_noise,
    /// renderer/session/error_metrics.h) is at most this; 0 = off. Needs 4 samples per pixel first.
    double noise_target = 0.0;
};

/// An invalid (NaN or infinite) sample, kept so that it can be replayed.
struct InvalidSample {
    int x, y;
    uint64_t sample;
};

/// Why a render stopped: the limit it reached, or the viewer's pause (Paused is never reported
/// by a session; a cancelled session reports None).
enum class StopReason { None, SppLimit, TimeLimit, NoiseTarget, Paused };
const char* stop_reason_name(StopReason r);

/// The limits of an accumulation; 0 turns a limit off.
struct RenderLimits {
    uint64_t spp = 0;      ///< samples per pixel
    double seconds = 0.0;  ///< rendering time
    double noise = 0.0;    ///< relative noise (estimate_noise().rel_noise, renderer/session/error_metrics.h)
};
/// Which limit an accumulation of `spp` samples per pixel, `seconds` of rendering and relative
/// noise `noise` (+infinity while unknown: before 4 samples per pixel) has reached, checked in
/// the order noise, spp, time. The one definition the session and the viewer both use.
StopReason limit_reached(const RenderLimits& limits, uint64_t spp, double seconds, double noise);

struct RenderProgress {
    uint64_t spp_done = 0;        ///< samples per pixel completed by every pixel
    uint64_t passes = 0;
    uint64_t pixel_samples = 0;   ///< samples taken so far (all pixels)
    uint64_t rays = 0;
    uint64_t invalid_samples = 0;
    double seconds = 0.0;
    bool finished = false;        ///< reached a limit (stop_reason says which)
    bool cancelled = false;
    StopReason stop_reason = StopReason::None;  ///< the limit it reached, once finished
};

class RenderSession {
public:
    RenderSession(std::shared_ptr<const RenderScene> scene, const Camera& camera, RenderSettings settings);
    /// Continues `film`, taken from an earlier session of the same scene, camera, seed and
    /// integrator (a film of another size is ignored: the render starts from zero). Its state
    /// is published at once; settings.spp and time_limit count from it (spp in total, time anew).
    RenderSession(std::shared_ptr<const RenderScene> scene, const Camera& camera, RenderSettings settings,
                  Film film);
    ~RenderSession();
    RenderSession(const RenderSession&) = delete;
    RenderSession& operator=(const RenderSession&) = delete;

    void start();
    /// Asks the workers to stop; returns at once. wait() joins.
    void cancel();
    void wait();
    bool running() const { return running_.load(); }

    /// Copies the latest published film state (after the last completed pass).
    FilmSnapshot snapshot() const;
    /// The same without a copy: the published snapshot itself, immutable (never null). A
    /// viewer that shows every pass takes this: the snapshot with its guides is some 80 bytes
    /// per pixel, and copying fresh memory costs page faults on every pass.
    std::shared_ptr<const FilmSnapshot> published() const;
    RenderProgress progress() const;
    std::vector<InvalidSample> invalid_samples() const;
    const RenderSettings& settings() const { return settings_; }
    /// Moves the film out as the workers left it (only once the session has stopped: after
    /// wait()). A cancelled pass leaves whole pixels: every pixel holds its samples 0..n-1.
    Film take_film();

    /// Renders synchronously on the calling thread (start + wait).
    void run() { start(); wait(); }

private:
    void render_loop();
    /// Renders samples [spp_begin, spp_end) of every pixel, or with `extra` (adaptive
    /// sampling), extra[pixel] samples after the pixel's current count.
    void render_pass(uint64_t spp_begin, uint64_t spp_end, const std::vector<uint32_t>* extra = nullptr);
    /// Publishes the film's state; `final_pass` forces guides of all samples.
    void publish(uint64_t passes, bool final_pass = false);

    std::shared_ptr<const RenderScene> scene_;
    Camera camera_;
    RenderSettings settings_;
    Film film_;

    std::thread thread_;
    std::atomic<bool> cancel_{false};
    std::atomic<bool> running_{false};
    std::atomic<uint64_t> pixel_samples_{0}, rays_{0}, invalid_{0}, passes_{0}, spp_done_{0};
    std::atomic<bool> finished_{false};
    std::atomic<StopReason> stop_reason_{StopReason::None};
    std::chrono::steady_clock::time_point t_start_;
    std::atomic<double> seconds_{0.0};

    mutable std::mutex snapshot_mutex_;
    std::shared_ptr<const FilmSnapshot> published_ = std::make_shared<const FilmSnapshot>();
    std::shared_ptr<FilmSnapshot> spare_;  ///< the previous publication, reused once nobody holds it
    std::shared_ptr<const AovImages> guides_;  ///< the newest published guides
    uint64_t guides_spp_ = 0;                  ///< the samples per pixel they were made from
    mutable std::mutex invalid_mutex_;
    std::vector<InvalidSample> invalid_list_;
};

}  // namespace ptcr
