#include "ui/render_worker.h"

#include <algorithm>
#include <limits>

#include "renderer/integrator/camera.h"

namespace ptcr::ui {

namespace {
double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

RenderController::Worker::Worker(RenderController& c) : c_(c), denoiser_(c.worker_nice_) {}

RenderController::Worker::Phase RenderController::Worker::phase() const {
    if (!session_ || render_done_) return Phase::Stopped;
    return final_stage() ? Phase::Refining : Phase::Preview;
}

bool RenderController::Worker::denoise_on() const {
    return dn_.mode != DenoiseMode::Off && req_.settings.integrator.debug_view == DebugView::Beauty;
}

void RenderController::Worker::run() {
    for (;;) {
        uint64_t dn_serial = 0;
        ViewDenoiseSettings dn_now;
        if (!wait_for_change(dn_serial, dn_now)) break;
        if (req_.serial != active_serial_ && !apply_request()) continue;  // baked: look again
        if (dn_serial != dn_seen_) apply_denoise_settings(dn_serial, dn_now);
        if (session_) poll_session();
        // Stopped (finished or paused): denoise the last image if the schedule skipped it.
        if (render_done_ && denoise_on() && raw_ && dn_submitted_ != raw_.get()) submit_denoise();
        publish_result_and_idle();
    }
    stop_session();
}

bool RenderController::Worker::wait_for_change(uint64_t& dn_serial, ViewDenoiseSettings& dn_now) {
    std::unique_lock<std::mutex> lock(c_.mutex_);
    c_.wake_.wait_for(lock, std::chrono::milliseconds(5), [&] {
        return c_.quit_ || c_.request_.serial != active_serial_ || c_.denoise_serial_ != dn_seen_;
    });
    if (c_.quit_) return false;
    req_ = c_.request_;
    dn_serial = c_.denoise_serial_;
    dn_now = c_.denoise_;
    return true;
}

bool RenderController::Worker::apply_request() {
    stop_session();  // keeps the image that is on screen
    stage_ = -1;
    const bool need_bake =
        req_.scene && (!scene_ || req_.scene_version != scene_version_ || req_.settings.use_bvh != scene_bvh_);
    if (need_bake) {
        bake();
        return false;
    }
    start_render();
    return true;
}

void RenderController::Worker::bake() {
    {
        std::lock_guard<std::mutex> lock(c_.mutex_);
        c_.stats_.baking = true;
        c_.stats_.rendering = false;
    }
    Diagnostics diag;
    BakeOptions opt;
    opt.use_bvh = req_.settings.use_bvh;
    opt.keep_instanced = req_.edit_object;
    auto t0 = Clock::now();
    // The previous bake lends its unchanged parts: moving an object rebuilds only the top level
    // (renderer/scene/render_scene.h).
    auto baked = RenderScene::bake(*req_.scene, opt, diag, scene_.get());
    scene_ = std::move(baked);
    scene_version_ = req_.scene_version;
    scene_bvh_ = req_.settings.use_bvh;
    std::lock_guard<std::mutex> lock(c_.mutex_);
    c_.baked_ = scene_;
    c_.baked_version_ = scene_version_;
    c_.bake_diag_ = std::move(diag);
    c_.stats_.baking = false;
    ++c_.stats_.bakes;
    c_.stats_.last_bake_seconds = ms_since(t0) * 1e-3;
}

void RenderController::Worker::reset_accumulation() {
    active_content_ = req_.content;
    resumable_ = false;
    resume_film_ = Film();
    carried_ = Carried{};
    raw_.reset();
    history_.clear();
    ++render_tag_;
    dn_submitted_ = nullptr;
    next_denoise_spp_ = 1;
    denoise_shown_ = false;
    denoiser_.clear();
    restart_time_ = Clock::now();
    first_shown_ = false;
}

void RenderController::Worker::start_render() {
    active_serial_ = req_.serial;
    // Same content and a stopped full-resolution accumulation of the same size: go on with it.
    // Anything else starts from zero with a preview.
    const bool resume = resumable_ && req_.content == active_content_ && resume_film_.width() == req_.width &&
                        resume_film_.height() == req_.height;
    if (!resume) reset_accumulation();
    render_done_ = false;
    StopReason stop = StopReason::None;
    if (resume) {
        // The accumulation may already be at a limit: then there is nothing to continue.
        const ViewRenderSettings& st = req_.settings;
        const double noise = raw_ && raw_->min_spp >= 4 && !history_.empty()
                                 ? history_.back().error
                                 : std::numeric_limits<double>::infinity();
        stop = limit_reached({st.max_spp, st.max_seconds, st.target_noise}, raw_ ? raw_->min_spp : 0,
                             carried_.seconds, noise);
    }
    {
        std::lock_guard<std::mutex> lock(c_.mutex_);
        RenderStats& stats = c_.stats_;
        if (resume) {
            ++stats.continues;
            c_.image_.request = active_serial_;  // the same pixels are right for this request
        } else {
            ++stats.restarts;
            c_.history_.clear();
            stats.relative_error = 0.0;
            stats.denoised_spp = 0;
        }
        stats.paused = req_.paused;
        stats.finished = stop != StopReason::None;
        stats.stop_reason = req_.paused ? StopReason::Paused : stop;
        stats.rendering = false;
        stats.width = req_.width;
        stats.height = req_.height;
        if (!scene_ || req_.width <= 0 || req_.height <= 0 || req_.paused || stop != StopReason::None)
            render_done_ = true;
    }
    if (render_done_) return;
    divisors_.clear();
    if (!resume)
        for (int d = std::max(1, req_.settings.preview_divisor); d > 1; d /= 4) divisors_.push_back(d);
    divisors_.push_back(1);
    start_stage(0, resume);
}

// The stages of a restart: 1/N resolution, 1/(N/4)... (each a quick single pass), then the full
// resolution refining up to the limits (continuing resume_film_ when `resume`).
void RenderController::Worker::start_stage(int s, bool resume) {
    const int div = divisors_[static_cast<size_t>(s)];
    const bool last = s + 1 == static_cast<int>(divisors_.size());
    RenderSettings rs;
    rs.width = std::max(1, req_.width / div);
    rs.height = std::max(1, req_.height / div);
    rs.seed = req_.settings.seed;
    rs.threads = req_.settings.threads;
    rs.integrator = req_.settings.integrator;
    if (!last) {
        rs.spp = s == 0 ? std::max<uint64_t>(1, req_.settings.preview_spp) : 1;
        rs.max_pass_spp = static_cast<uint32_t>(rs.spp);
    } else {
        rs.spp = req_.settings.max_spp;
        if (req_.settings.max_seconds > 0.0)
            rs.time_limit = std::max(1e-3, req_.settings.max_seconds - carried_.seconds);
        rs.max_pass_spp = std::max(1u, req_.settings.max_pass_spp);
        rs.noise_target = std::max(0.0, req_.settings.target_noise);
        rs.adaptive.enabled = req_.settings.adaptive;
    }
    Camera camera(req_.camera, rs.width, rs.height);
    if (resume && last)
        session_ = std::make_unique<RenderSession>(scene_, camera, rs, std::move(resume_film_));
    else
        session_ = std::make_unique<RenderSession>(scene_, camera, rs);
    resume_film_ = Film();
    resumable_ = false;
    session_->start();
    stage_ = s;
    shown_passes_ = 0;
}

void RenderController::Worker::stop_session() {
    if (!session_) return;
    session_->cancel();
    session_->wait();
    if (final_stage()) {
        const RenderProgress p = session_->progress();
        carried_.passes += p.passes;
        carried_.rays += p.rays;
        carried_.invalid += p.invalid_samples;
        carried_.seconds += p.seconds;
        resume_film_ = session_->take_film();
        resumable_ = resume_film_.width() > 0;
    }
    session_.reset();
}

// Denoise settings changed: filter the newest image again (or show it raw).
void RenderController::Worker::apply_denoise_settings(uint64_t dn_serial, const ViewDenoiseSettings& dn_now) {
    dn_seen_ = dn_serial;
    dn_ = dn_now;
    if (denoise_on()) {
        if (raw_) submit_denoise();
        return;
    }
    denoiser_.clear();
    dn_submitted_ = nullptr;
    if (denoise_shown_ && raw_) {
        std::lock_guard<std::mutex> lock(c_.mutex_);
        show(raw_, false, false);
        c_.stats_.denoised_spp = 0;
    }
    denoise_shown_ = false;
}

void RenderController::Worker::submit_denoise() {
    DenoiseJob job;
    job.film = raw_;
    job.settings = dn_;
    job.tag = render_tag_;
    denoiser_.submit(std::move(job));
    dn_submitted_ = raw_.get();
}

void RenderController::Worker::show(std::shared_ptr<const FilmSnapshot> film, bool preview, bool denoised) {
    DisplayImage& image = c_.image_;
    image.film = std::move(film);
    ++image.serial;
    image.preview = preview;
    image.denoised = denoised;
    image.scene_version = scene_version_;
    image.request = active_serial_;
}

void RenderController::Worker::poll_session() {
    // running() first: once it reads false, the progress read after it is final.
    const bool running = session_->running();
    const RenderProgress p = session_->progress();
    if (p.passes != shown_passes_) {
        shown_passes_ = p.passes;
        publish_pass(running, p.seconds);
    }
    {
        std::lock_guard<std::mutex> lock(c_.mutex_);
        RenderStats& stats = c_.stats_;
        stats.rendering = running;
        if (final_stage()) {
            stats.passes = carried_.passes + p.passes;
            stats.seconds = carried_.seconds + p.seconds;
            stats.mrays_per_s =
                stats.seconds > 0.0 ? static_cast<double>(carried_.rays + p.rays) / stats.seconds * 1e-6 : 0.0;
            stats.invalid_samples = carried_.invalid + p.invalid_samples;
        }
    }
    if (running || render_done_) return;
    if (phase() == Phase::Preview) {
        stop_session();
        start_stage(stage_ + 1, false);
        return;
    }
    // Refining ended: keep the finished session object until the next change; nothing runs.
    render_done_ = true;
    std::lock_guard<std::mutex> lock(c_.mutex_);
    c_.stats_.finished = p.finished;
    c_.stats_.stop_reason = p.finished ? p.stop_reason : StopReason::None;
}

// A completed pass: the newest snapshot goes on screen (unless a denoised image is shown), into
// the noise history and, on the doubling schedule, to the denoiser.
void RenderController::Worker::publish_pass(bool running, double session_seconds) {
    std::shared_ptr<const FilmSnapshot> snap = session_->published();
    const double rse = relative_standard_error(*snap);
    const bool full = final_stage();
    if (full) {
        raw_ = snap;
        history_.push_back({carried_.seconds + session_seconds, snap->mean_spp, rse});
        if (history_.size() > kMaxHistory) {  // drop every other point but the newest
            size_t k = 0;
            for (size_t i = 0; i + 1 < history_.size(); i += 2) history_[k++] = history_[i];
            history_[k++] = history_.back();
            history_.resize(k);
        }
        if (denoise_on() && (snap->min_spp >= next_denoise_spp_ || !running)) {
            submit_denoise();
            next_denoise_spp_ = 2 * std::max<uint64_t>(1, snap->min_spp);
        }
    }
    std::lock_guard<std::mutex> lock(c_.mutex_);
    if (!(full && denoise_on() && denoise_shown_)) show(snap, !full, false);
    if (full) c_.history_ = history_;
    c_.stats_.spp = snap->min_spp;
    if (full) c_.stats_.relative_error = rse;  // a preview's noise says nothing
    if (!first_shown_) {
        first_shown_ = true;
        c_.stats_.first_image_ms = ms_since(restart_time_);
    }
}

void RenderController::Worker::publish_result_and_idle() {
    std::optional<DenoiseResult> result = denoiser_.take_result();
    const bool dn_busy = denoiser_.busy();
    std::lock_guard<std::mutex> lock(c_.mutex_);
    if (result && result->tag == render_tag_ && denoise_on()) {
        show(result->film, false, true);
        denoise_shown_ = true;
        c_.stats_.denoised_spp = result->spp;
        ++c_.stats_.denoise_runs;
        c_.stats_.denoise_seconds = result->seconds;
    }
    c_.stats_.denoising = dn_busy;
    // Idle only when this turn saw the newest request and denoise settings.
    c_.idle_ = render_done_ && !dn_busy && c_.request_.serial == active_serial_ && c_.denoise_serial_ == dn_seen_;
}

}  // namespace ptcr::ui
