#include "ui/render_controller.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "renderer/camera.h"
#include "renderer/render_session.h"

namespace ptcr::ui {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}
bool same_integrator(const IntegratorSettings& a, const IntegratorSettings& b) {
    return a.max_bounces == b.max_bounces && a.sampler == b.sampler && a.debug_view == b.debug_view &&
           a.debug_bounce == b.debug_bounce;
}
}  // namespace

bool ViewRenderSettings::operator==(const ViewRenderSettings& o) const {
    return max_pass_spp == o.max_pass_spp && max_spp == o.max_spp && max_seconds == o.max_seconds &&
           threads == o.threads && same_integrator(integrator, o.integrator) && use_bvh == o.use_bvh &&
           seed == o.seed && preview_divisor == o.preview_divisor && preview_spp == o.preview_spp;
}

double relative_standard_error(const FilmSnapshot& film) {
    const size_t n = film.variance.size();
    if (n == 0 || film.rgb.size() != 3 * n) return 0.0;
    double var_sum = 0.0, lum_sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
        var_sum += double(film.variance[i]);
        lum_sum += 0.2126 * double(film.rgb[3 * i]) + 0.7152 * double(film.rgb[3 * i + 1]) +
                   0.0722 * double(film.rgb[3 * i + 2]);
    }
    const double mean = lum_sum / static_cast<double>(n);
    if (!(mean > 0.0) || !std::isfinite(mean)) return 0.0;
    return std::sqrt(var_sum / static_cast<double>(n)) / mean;
}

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

void RenderController::post(const std::function<void(Request&)>& change) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        change(request_);
        ++request_.serial;
        idle_ = false;
    }
    wake_.notify_all();
}

void RenderController::set_scene(std::shared_ptr<const SceneDesc> scene, uint64_t version) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (request_.scene && request_.scene_version == version) return;
    }
    post([&](Request& r) {
        r.scene = std::move(scene);
        r.scene_version = version;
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
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (request_.settings == settings) return;
    }
    post([&](Request& r) { r.settings = settings; });
}

void RenderController::set_paused(bool paused) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (request_.paused == paused) return;
    }
    post([&](Request& r) { r.paused = paused; });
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

// The worker's loop: compare the latest request with what is running and act on the difference.
void RenderController::worker_loop() {
    // Baking and rendering (the session threads and their OpenMP team inherit this) run at a
    // lower priority than the UI thread, so the window stays responsive on a busy machine.
    if (worker_nice_ > 0)
        static_cast<void>(setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), worker_nice_));
    std::unique_ptr<RenderSession> session;
    int stage = -1;  // index into `divisors`; the last is the full resolution
    uint64_t active_serial = ~uint64_t(0);
    uint64_t shown_passes = 0;
    std::shared_ptr<const RenderScene> scene;
    uint64_t scene_version = 0;
    bool scene_bvh = true;
    Request req;
    Clock::time_point restart_time = Clock::now();
    bool first_shown = false;

    auto stop_session = [&] {
        if (!session) return;
        session->cancel();
        session->wait();
        session.reset();
    };
    // The stages of a restart: 1/N resolution, 1/(N/4)... (each a quick single pass), then the
    // full resolution refining up to the limits.
    std::vector<int> divisors;
    auto start_stage = [&](int s) {
        const int div = divisors[static_cast<size_t>(s)];
        const bool last = s + 1 == static_cast<int>(divisors.size());
        RenderSettings rs;
        rs.width = std::max(1, req.width / div);
        rs.height = std::max(1, req.height / div);
        rs.seed = req.settings.seed;
        rs.threads = req.settings.threads;
        rs.integrator = req.settings.integrator;
        if (!last) {
            rs.spp = s == 0 ? std::max<uint64_t>(1, req.settings.preview_spp) : 1;
            rs.max_pass_spp = static_cast<uint32_t>(rs.spp);
        } else {
            rs.spp = req.settings.max_spp;
            rs.time_limit = req.settings.max_seconds;
            rs.max_pass_spp = std::max(1u, req.settings.max_pass_spp);
        }
        Camera camera(req.camera, rs.width, rs.height);
        session = std::make_unique<RenderSession>(scene, camera, rs);
        session->start();
        stage = s;
        shown_passes = 0;
    };

    for (;;) {
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait_for(lock, std::chrono::milliseconds(5),
                           [&] { return quit_ || request_.serial != active_serial; });
            if (quit_) break;
            req = request_;
        }
        if (req.serial != active_serial) {
            stop_session();  // keeps the image that is on screen
            stage = -1;
            const bool need_bake = req.scene && (!scene || req.scene_version != scene_version ||
                                                 req.settings.use_bvh != scene_bvh);
            if (need_bake) {
                {
                    std::lock_guard<std::mutex> lock(mutex_);
                    stats_.baking = true;
                    stats_.rendering = false;
                }
                Diagnostics diag;
                BakeOptions opt;
                opt.use_bvh = req.settings.use_bvh;
                auto t0 = Clock::now();
                // The previous bake lends its unchanged parts: moving an object rebuilds
                // only the top level (renderer/render_scene.h).
                auto baked = RenderScene::bake(*req.scene, opt, diag, scene.get());
                scene = std::move(baked);
                scene_version = req.scene_version;
                scene_bvh = req.settings.use_bvh;
                std::lock_guard<std::mutex> lock(mutex_);
                baked_ = scene;
                baked_version_ = scene_version;
                bake_diag_ = std::move(diag);
                stats_.baking = false;
                ++stats_.bakes;
                stats_.last_bake_seconds = ms_since(t0) * 1e-3;
                continue;  // the request may have changed while baking: look again
            }
            active_serial = req.serial;
            restart_time = Clock::now();
            first_shown = false;
            {
                std::lock_guard<std::mutex> lock(mutex_);
                ++stats_.restarts;
                stats_.paused = req.paused;
                stats_.finished = false;
                stats_.rendering = false;
                stats_.width = req.width;
                stats_.height = req.height;
                if (!scene || req.width <= 0 || req.height <= 0 || req.paused) {
                    idle_ = true;
                    continue;
                }
            }
            divisors.clear();
            for (int d = std::max(1, req.settings.preview_divisor); d > 1; d /= 4) divisors.push_back(d);
            divisors.push_back(1);
            start_stage(0);
        }
        if (!session) continue;

        // running() first: once it reads false, the progress read after it is final.
        const bool running = session->running();
        const RenderProgress p = session->progress();
        if (p.passes != shown_passes) {
            shown_passes = p.passes;
            auto snap = std::make_shared<FilmSnapshot>(session->snapshot());
            const double rse = relative_standard_error(*snap);
            std::lock_guard<std::mutex> lock(mutex_);
            image_.film = std::move(snap);
            ++image_.serial;
            image_.preview = stage + 1 < static_cast<int>(divisors.size());
            image_.scene_version = scene_version;
            image_.request = active_serial;
            stats_.spp = image_.film->min_spp;
            stats_.relative_error = rse;
            if (!first_shown) {
                first_shown = true;
                stats_.first_image_ms = ms_since(restart_time);
            }
        }
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stats_.rendering = running;
            if (stage + 1 == static_cast<int>(divisors.size())) {
                stats_.passes = p.passes;
                stats_.seconds = p.seconds;
                stats_.mrays_per_s = p.seconds > 0.0 ? static_cast<double>(p.rays) / p.seconds * 1e-6 : 0.0;
                stats_.invalid_samples = p.invalid_samples;
            }
        }
        if (!running) {
            if (stage + 1 < static_cast<int>(divisors.size())) {
                stop_session();
                start_stage(stage + 1);
            } else {
                std::lock_guard<std::mutex> lock(mutex_);
                stats_.finished = p.finished;
                idle_ = true;
                // Keep the finished session object until the next change; nothing runs.
            }
        }
    }
    stop_session();
}

}  // namespace ptcr::ui
