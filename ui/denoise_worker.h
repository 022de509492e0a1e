#pragma once
// Denoising for the viewer, off the UI thread and off the render controller's loop: a worker
// thread that takes the newest job (a film snapshot and the denoise settings), runs the
// à-trous filter guided by the snapshot's own guides (its Denoiser keeps the guide planes
// while the guides are the same) and publishes the denoised snapshot, reusing the memory of
// ones the display has let go of. GL-free.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "engine/scene_desc.h"
#include "renderer/integrator/aov.h"
#include "renderer/session/denoise.h"
#include "renderer/session/film.h"
#include "renderer/scene/render_scene.h"

namespace ptcr::ui {

enum class DenoiseMode { Off, ATrous, Median };

/// What the Display panel edits. Changing it never restarts rendering.
struct ViewDenoiseSettings {
    DenoiseMode mode = DenoiseMode::Off;
    /// À-trous: iterations, sigma_color, sigma_normal, sigma_depth, strength. Median: strength
    /// is the blend of the 3x3 median. `median` and `demodulate` are used as they are.
    DenoiseSettings params;
    bool operator==(const ViewDenoiseSettings&) const = default;
};

struct DenoiseJob {
    std::shared_ptr<const FilmSnapshot> film;   ///< the raw image to denoise, with its guides
    ViewDenoiseSettings settings;
    uint64_t tag = 0;      ///< returned with the result (the controller's render identity)
};

struct DenoiseResult {
    std::shared_ptr<const FilmSnapshot> film;  ///< the raw snapshot with denoised rgb
    uint64_t tag = 0;
    uint64_t spp = 0;            ///< min_spp of the input
    double seconds = 0.0;        ///< the filter's time
};

/// The denoised image of `film` with the settings (mode Off: the input) into `out`.
/// `denoiser` keeps the filter's working memory between calls.
void denoise_image(const FilmSnapshot& film, const ViewDenoiseSettings& s, Denoiser& denoiser, std::vector<float>& out);

class DenoiseWorker {
public:
    /// `worker_nice` > 0 lowers the thread's priority (Linux nice), like the render workers.
    explicit DenoiseWorker(int worker_nice = 0);
    ~DenoiseWorker();
    DenoiseWorker(const DenoiseWorker&) = delete;
    DenoiseWorker& operator=(const DenoiseWorker&) = delete;

    /// Queues a job, replacing one that has not started.
    void submit(DenoiseJob job);
    /// Drops a queued job and any result not taken yet (a running job's result still comes).
    void clear();
    /// The newest finished result, once.
    std::optional<DenoiseResult> take_result();
    /// A job is queued or running, or its result has not been taken yet.
    bool busy() const;

private:
    void loop();
    std::shared_ptr<FilmSnapshot> recycled_output();  ///< worker thread only

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<DenoiseJob> pending_;
    std::optional<DenoiseResult> result_;
    bool running_job_ = false;
    bool quit_ = false;
    int worker_nice_ = 0;
    Denoiser denoiser_;  ///< worker thread only
    std::vector<std::shared_ptr<FilmSnapshot>> pool_;  ///< published outputs, reused (worker thread only)
    std::thread thread_;
};

}  // namespace ptcr::ui
