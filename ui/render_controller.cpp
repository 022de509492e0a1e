#include "ui/render_controller.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "renderer/integrator/camera.h"
#include "renderer/session/error_metrics.h"
#include "renderer/session/render_session.h"
#include "ui/render_worker.h"
#include "ui/thread_priority.h"

namespace ptcr::ui {

bool same_content(const ViewRenderSettings& a, const ViewRenderSettings& b) {
    return a.integrator == b.integrator && a.use_bvh == b.use_bvh && a.seed == b.seed && a.adaptive == b.adaptive;
}

double relative_standard_error(const FilmSnapshot& film) { return estimate_noise(film).rel_noise; }

RenderController::RenderController(int worker_nice) : worker_nice_(worker_nice) {
    thread_ = std::thread([this] { worker_loop(); });
}

RenderController::~RenderController() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void RenderController::post(const std::function<void(Request&)>& change, bool content) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        change(request_);
        ++request_.serial;
        if (content) ++request_.content;
        idle_ = false;
    }
    wake_.notify_all();
}

void RenderController::set_scene(std::shared_ptr<const SceneDesc> scene, uint64_t version, int edit_object) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (request_.scene && request_.scene_version == version) {
            request_.edit_object = edit_object;  // for the next bake; not a reason to bake
            return;
        }
    }
    post([&](Request& r) {
        r.scene = std::move(scene);
        r.scene_version = version;
        r.edit_object = edit_object;
    });
}

void RenderController::set_camera(const CameraDesc& camera) {
    post([&](Request& r) { r.camera = camera; });
}

void RenderController::set_resolution(int width, int height) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (request_.width == width && request_.height == height) return;
    }
    post([&](Request& r) {
        r.width = width;
        r.height = height;
    });
}

void RenderController::set_settings(const ViewRenderSettings& settings) {
    bool content = true;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (request_.settings == settings) return;
        content = !same_content(request_.settings, settings);
    }
    post([&](Request& r) { r.settings = settings; }, content);
}

void RenderController::set_paused(bool paused) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (request_.paused == paused) return;
    }
    post([&](Request& r) { r.paused = paused; }, false);
}

void RenderController::set_denoise(const ViewDenoiseSettings& settings) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (denoise_ == settings) return;
        denoise_ = settings;
        ++denoise_serial_;
        idle_ = false;
    }
    wake_.notify_all();
}

ViewDenoiseSettings RenderController::denoise_settings() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return denoise_;
}

std::vector<NoiseSample> RenderController::noise_history() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return history_;
}

DisplayImage RenderController::image() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return image_;
}

uint64_t RenderController::request() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return request_.serial;
}

RenderStats RenderController::stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
}

std::shared_ptr<const RenderScene> RenderController::baked_scene(uint64_t* version) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (version) *version = baked_version_;
    return baked_;
}

bool RenderController::bake_pending() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return request_.scene && (!baked_ || request_.scene_version != baked_version_);
}

Diagnostics RenderController::bake_diagnostics() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return bake_diag_;
}

bool RenderController::idle() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return idle_;
}

void RenderController::worker_loop() {
    // Baking and rendering (the session threads and their OpenMP team inherit this) run at a
    // lower priority than the UI thread, so the window stays responsive on a busy machine.
    lower_this_thread_priority(worker_nice_);
    Worker(*this).run();
}

}  // namespace ptcr::ui
