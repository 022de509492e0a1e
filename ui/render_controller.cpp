#include "ui/render_controller.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "renderer/integrator/camera.h"
#include "renderer/session/error_metrics.h"
#include "renderer/session/render_session.h"
#include "ui/thread_priority.h"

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
// Settings that change what the accumulated image converges to (or how its samples are drawn).
bool same_content(const ViewRenderSettings& a, const ViewRenderSettings& b) {
    return same_integrator(a.integrator, b.integrator) && a.use_bvh == b.use_bvh && a.seed == b.seed &&
           a.adaptive == b.adaptive;
}
}  // namespace

bool ViewRenderSettings::operator==(const ViewRenderSettings& o) const {
    return max_pass_spp == o.max_pass_spp && max_spp == o.max_spp && max_seconds == o.max_seconds &&
           target_noise == o.target_noise && threads == o.threads && same_integrator(integrator, o.integrator) &&
           use_bvh == o.use_bvh && adaptive == o.adaptive && seed == o.seed && preview_divisor == o.preview_divisor &&
           preview_spp == o.preview_spp;
}

const char* stop_reason_name(StopReason r) {
    switch (r) {
    case StopReason::None: return "none";
    case StopReason::SppLimit: return "spp limit";
    case StopReason::TimeLimit: return "time limit";
    case StopReason::NoiseTarget: return "noise target";
    case StopReason::Paused: return "paused";
    }
    return "none";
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

// The worker's loop: compare the latest request with what is running and act on the difference.
void RenderController::worker_loop() {
    // Baking and rendering (the session threads and their OpenMP team inherit this) run at a
    // lower priority than the UI thread, so the window stays responsive on a busy machine.
    lower_this_thread_priority(worker_nice_);
    DenoiseWorker denoiser(worker_nice_);
    std::unique_ptr<RenderSession> session;
    int stage = -1;  // index into `divisors`; the last is the full resolution
    uint64_t active_serial = ~uint64_t(0), active_content = ~uint64_t(0);
    uint64_t shown_passes = 0;
    std::shared_ptr<const RenderScene> scene;
    uint64_t scene_version = 0;
    bool scene_bvh = true;
    Request req;
    Clock::time_point restart_time = Clock::now();
    bool first_shown = false;
    bool render_done = false;  // nothing to render for the current request

    // The accumulation of the current content, carried over sessions that continue it.
    struct Carried {
        uint64_t passes = 0, rays = 0, invalid = 0;
        double seconds = 0.0;
    } carried;
    Film resume_film;           // the stopped full-resolution session's film
    bool resumable = false;
    std::shared_ptr<const FilmSnapshot> raw;  // the newest full-resolution raw image
    std::vector<NoiseSample> history;

    // Denoising: what was last sent to the denoiser, and the identity of the current render
    // (results of an older one are dropped).
    ViewDenoiseSettings dn;
    uint64_t dn_seen = ~uint64_t(0);
    uint64_t render_tag = 0;
    const FilmSnapshot* dn_submitted = nullptr;
    uint64_t next_denoise_spp = 1;
    bool denoise_shown = false;

    std::vector<int> divisors;
    auto final_stage = [&] { return stage >= 0 && stage + 1 == static_cast<int>(divisors.size()); };
    auto stop_session = [&] {
        if (!session) return;
        session->cancel();
        session->wait();
        if (final_stage()) {
            const RenderProgress p = session->progress();
            carried.passes += p.passes;
            carried.rays += p.rays;
            carried.invalid += p.invalid_samples;
            carried.seconds += p.seconds;
            resume_film = session->take_film();
            resumable = resume_film.width() > 0;
        }
        session.reset();
    };
    auto denoise_on = [&] { return dn.mode != DenoiseMode::Off && req.settings.integrator.debug_view == DebugView::Beauty; };
    auto submit_denoise = [&] {
        DenoiseJob job;
        job.film = raw;
        job.scene = scene;
        job.camera = req.camera;
        job.aov_key = render_tag;
        job.seed = req.settings.seed;
        job.threads = req.settings.threads;
        job.settings = dn;
        job.tag = render_tag;
        denoiser.submit(std::move(job));
        dn_submitted = raw.get();
    };
    // Publishes `film` as the displayed image (under mutex_).
    auto show = [&](std::shared_ptr<const FilmSnapshot> film, bool preview, bool denoised) {
        image_.film = std::move(film);
        ++image_.serial;
        image_.preview = preview;
        image_.denoised = denoised;
        image_.scene_version = scene_version;
        image_.request = active_serial;
    };
    // The stages of a restart: 1/N resolution, 1/(N/4)... (each a quick single pass), then the
    // full resolution refining up to the limits (continuing `resume_film` when `resume`).
    auto start_stage = [&](int s, bool resume) {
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
            if (req.settings.max_seconds > 0.0) rs.time_limit = std::max(1e-3, req.settings.max_seconds - carried.seconds);
            rs.max_pass_spp = std::max(1u, req.settings.max_pass_spp);
            rs.noise_target = std::max(0.0, req.settings.target_noise);
            rs.adaptive.enabled = req.settings.adaptive;
        }
        Camera camera(req.camera, rs.width, rs.height);
        if (resume && last)
            session = std::make_unique<RenderSession>(scene, camera, rs, std::move(resume_film));
        else
            session = std::make_unique<RenderSession>(scene, camera, rs);
        resume_film = Film();
        resumable = false;
        session->start();
        stage = s;
        shown_passes = 0;
    };
    // Which limit the accumulation has reached, if any (the session checks the same ones).
    auto limit_reached = [&](double session_seconds) -> StopReason {
        const ViewRenderSettings& st = req.settings;
        if (st.target_noise > 0.0 && raw && raw->min_spp >= 4 && !history.empty() &&
            history.back().error <= st.target_noise)
            return StopReason::NoiseTarget;
        if (st.max_spp > 0 && raw && raw->min_spp >= st.max_spp) return StopReason::SppLimit;
        if (st.max_seconds > 0.0 && carried.seconds + session_seconds >= st.max_seconds) return StopReason::TimeLimit;
        return StopReason::None;
    };

    for (;;) {
        uint64_t dn_serial = 0;
        ViewDenoiseSettings dn_now;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait_for(lock, std::chrono::milliseconds(5), [&] {
                return quit_ || request_.serial != active_serial || denoise_serial_ != dn_seen;
            });
            if (quit_) break;
            req = request_;
            dn_serial = denoise_serial_;
            dn_now = denoise_;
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
                // only the top level (renderer/scene/render_scene.h).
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
            // Same content and a stopped full-resolution accumulation of the same size: go on
            // with it. Anything else starts from zero with a preview.
            const bool resume = resumable && req.content == active_content && resume_film.width() == req.width &&
                                resume_film.height() == req.height;
            if (!resume) {
                active_content = req.content;
                resumable = false;
                resume_film = Film();
                carried = Carried{};
                raw.reset();
                history.clear();
                ++render_tag;
                dn_submitted = nullptr;
                next_denoise_spp = 1;
                denoise_shown = false;
                denoiser.clear();
                restart_time = Clock::now();
                first_shown = false;
            }
            render_done = false;
            StopReason stop = StopReason::None;
            if (resume) stop = limit_reached(0.0);
            {
                std::lock_guard<std::mutex> lock(mutex_);
                if (resume) {
                    ++stats_.continues;
                    image_.request = active_serial;  // the same pixels are right for this request
                } else {
                    ++stats_.restarts;
                    history_.clear();
                    stats_.relative_error = 0.0;
                    stats_.denoised_spp = 0;
                }
                stats_.paused = req.paused;
                stats_.finished = stop != StopReason::None;
                stats_.stop_reason = req.paused ? StopReason::Paused : stop;
                stats_.rendering = false;
                stats_.width = req.width;
                stats_.height = req.height;
                if (!scene || req.width <= 0 || req.height <= 0 || req.paused || stop != StopReason::None)
                    render_done = true;
            }
            if (!render_done) {
                divisors.clear();
                if (!resume)
                    for (int d = std::max(1, req.settings.preview_divisor); d > 1; d /= 4) divisors.push_back(d);
                divisors.push_back(1);
                start_stage(0, resume);
            }
        }

        // Denoise settings changed: filter the newest image again (or show it raw).
        if (dn_serial != dn_seen) {
            dn_seen = dn_serial;
            dn = dn_now;
            if (!denoise_on()) {
                denoiser.clear();
                dn_submitted = nullptr;
                if (denoise_shown && raw) {
                    std::lock_guard<std::mutex> lock(mutex_);
                    show(raw, false, false);
                    stats_.denoised_spp = 0;
                }
                denoise_shown = false;
            } else if (raw) {
                submit_denoise();
            }
        }

        if (session) {
            // running() first: once it reads false, the progress read after it is final.
            const bool running = session->running();
            const RenderProgress p = session->progress();
            if (p.passes != shown_passes) {
                shown_passes = p.passes;
                auto snap = std::make_shared<const FilmSnapshot>(session->snapshot());
                const double rse = relative_standard_error(*snap);
                if (final_stage()) {
                    raw = snap;
                    history.push_back({carried.seconds + p.seconds, snap->mean_spp, rse});
                    if (history.size() > kMaxHistory) {  // drop every other point but the newest
                        size_t k = 0;
                        for (size_t i = 0; i + 1 < history.size(); i += 2) history[k++] = history[i];
                        history[k++] = history.back();
                        history.resize(k);
                    }
                    // Denoise on a doubling schedule (and when the render stops, below).
                    if (denoise_on() && (snap->min_spp >= next_denoise_spp || !running)) {
                        submit_denoise();
                        next_denoise_spp = 2 * std::max<uint64_t>(1, snap->min_spp);
                    }
                }
                std::lock_guard<std::mutex> lock(mutex_);
                // With a denoised image on screen, the raw passes in between only update the stats.
                if (!(final_stage() && denoise_on() && denoise_shown)) show(snap, !final_stage(), false);
                if (final_stage()) history_ = history;
                stats_.spp = snap->min_spp;
                if (final_stage()) stats_.relative_error = rse;  // a preview's noise says nothing
                if (!first_shown) {
                    first_shown = true;
                    stats_.first_image_ms = ms_since(restart_time);
                }
            }
            {
                std::lock_guard<std::mutex> lock(mutex_);
                stats_.rendering = running;
                if (final_stage()) {
                    stats_.passes = carried.passes + p.passes;
                    stats_.seconds = carried.seconds + p.seconds;
                    stats_.mrays_per_s =
                        stats_.seconds > 0.0 ? static_cast<double>(carried.rays + p.rays) / stats_.seconds * 1e-6 : 0.0;
                    stats_.invalid_samples = carried.invalid + p.invalid_samples;
                }
            }
            if (!running && !render_done) {
                if (!final_stage()) {
                    stop_session();
                    start_stage(stage + 1, false);
                } else {
                    // Keep the finished session object until the next change; nothing runs.
                    render_done = true;
                    const StopReason why = limit_reached(p.seconds);
                    std::lock_guard<std::mutex> lock(mutex_);
                    stats_.finished = p.finished;
                    stats_.stop_reason = p.finished ? why : StopReason::None;
                }
            }
        }
        // Stopped (finished or paused): denoise the last image if the schedule skipped it.
        if (render_done && denoise_on() && raw && dn_submitted != raw.get()) submit_denoise();

        std::optional<DenoiseResult> result = denoiser.take_result();
        const bool dn_busy = denoiser.busy();
        std::lock_guard<std::mutex> lock(mutex_);
        if (result && result->tag == render_tag && denoise_on()) {
            show(result->film, false, true);
            denoise_shown = true;
            stats_.denoised_spp = result->spp;
            ++stats_.denoise_runs;
            stats_.denoise_seconds = result->seconds;
            if (result->aov_seconds > 0.0) stats_.aov_seconds = result->aov_seconds;
        }
        stats_.denoising = dn_busy;
        // Idle only when this iteration saw the newest request and denoise settings.
        idle_ = render_done && !dn_busy && request_.serial == active_serial && denoise_serial_ == dn_seen;
    }
    stop_session();
}

}  // namespace ptcr::ui
