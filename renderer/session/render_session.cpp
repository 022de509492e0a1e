#include "renderer/session/render_session.h"

#include "renderer/integrator/aov.h"
#include "renderer/session/error_metrics.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ptcr {

RenderSession::RenderSession(std::shared_ptr<const RenderScene> scene, const Camera& camera,
                             RenderSettings settings)
    : scene_(std::move(scene)), camera_(camera), settings_(settings),
      film_(settings.width, settings.height) {
    settings_.tile_size = std::max(1, settings_.tile_size);
    settings_.max_pass_spp = std::max(1u, settings_.max_pass_spp);
    if (scene_) camera_.set_render_origin(scene_->render_origin());
}

RenderSession::RenderSession(std::shared_ptr<const RenderScene> scene, const Camera& camera,
                             RenderSettings settings, Film film)
    : RenderSession(std::move(scene), camera, settings) {
    if (film.width() != settings_.width || film.height() != settings_.height) return;
    film_ = std::move(film);
    publish(0);
    spp_done_ = published_->min_spp;
}

Film RenderSession::take_film() {
    if (running_.load()) return Film();
    return std::move(film_);
}

RenderSession::~RenderSession() {
    cancel();
    wait();
}

void RenderSession::start() {
    if (running_.load() || thread_.joinable()) return;
    cancel_ = false;
    running_ = true;
    t_start_ = std::chrono::steady_clock::now();
    thread_ = std::thread([this] { render_loop(); });
}

void RenderSession::cancel() { cancel_ = true; }

void RenderSession::wait() {
    if (thread_.joinable()) thread_.join();
}

FilmSnapshot RenderSession::snapshot() const {
    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    return *published_;
}

std::shared_ptr<const FilmSnapshot> RenderSession::published() const {
    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    return published_;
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

StopReason limit_reached(const RenderLimits& limits, uint64_t spp, double seconds, double noise) {
    if (limits.noise > 0.0 && noise <= limits.noise) return StopReason::NoiseTarget;
    if (limits.spp > 0 && spp >= limits.spp) return StopReason::SppLimit;
    if (limits.seconds > 0.0 && seconds >= limits.seconds) return StopReason::TimeLimit;
    return StopReason::None;
}

RenderProgress RenderSession::progress() const {
    RenderProgress p;
    p.spp_done = spp_done_.load();
    p.passes = passes_.load();
    p.pixel_samples = pixel_samples_.load();
    p.rays = rays_.load();
    p.invalid_samples = invalid_.load();
    p.finished = finished_.load();
    p.stop_reason = stop_reason_.load();
    p.cancelled = cancel_.load() && !p.finished;
    if (running_.load())
        p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count();
    else
        p.seconds = seconds_.load();
    return p;
}

std::vector<InvalidSample> RenderSession::invalid_samples() const {
    std::lock_guard<std::mutex> lock(invalid_mutex_);
    return invalid_list_;
}

void RenderSession::publish(uint64_t passes, bool final_pass) {
    // Fill the snapshot published before the last one when no reader holds it any more (its
    // buffers are already allocated and paged in), else a new one.
    std::shared_ptr<FilmSnapshot> s;
    if (spare_ && spare_.use_count() == 1) s = std::move(spare_);
    else s = std::make_shared<FilmSnapshot>();
    spare_.reset();
    // New guides when the sample count has doubled since the last ones, and on the last pass;
    // otherwise the previous ones, shared.
    const uint64_t spp = film_.width() > 0 ? film_.pixel(0, 0).count : 0;
    const bool fresh_guides = !guides_ || final_pass || spp >= 2 * guides_spp_;
    film_.snapshot(*s, fresh_guides);
    if (fresh_guides) {
        guides_ = s->guides;
        guides_spp_ = std::max<uint64_t>(spp, 1);
    } else {
        s->guides = guides_;
    }
    s->passes = passes;
    s->sampler = settings_.integrator.sampler;
    std::shared_ptr<const FilmSnapshot> old;
    {
        std::lock_guard<std::mutex> lock(snapshot_mutex_);
        old = std::move(published_);
        published_ = s;
    }
    // Recycle the old one only if this session is its last holder (const_pointer_cast is safe:
    // nobody else can read it then, and it was created non-const here).
    if (old && old.use_count() == 1) spare_ = std::const_pointer_cast<FilmSnapshot>(old);
}

void RenderSession::render_loop() {
    using clock = std::chrono::steady_clock;
    // A continued film goes on from its samples (adaptive: from its mean count, as passes
    // count samples per pixel on average), with passes as long as the work done so far.
    uint64_t done = spp_done_.load();
    const uint64_t warm_up = std::max<uint64_t>(2, settings_.adaptive.uniform_spp);
    if (settings_.adaptive.enabled && done >= warm_up)
        done = std::max(done, static_cast<uint64_t>(std::floor(published_->mean_spp)));
    uint64_t pass_spp = std::clamp<uint64_t>(done, 1, settings_.max_pass_spp);
    double seconds_per_spp = 0.0;
    const uint64_t target = settings_.spp;
    const double time_limit = settings_.time_limit;
    const RenderLimits limits{target, time_limit, settings_.noise_target};
    double noise = std::numeric_limits<double>::infinity();  // of the film after the last pass, when a noise target asks for it
    StopReason why = StopReason::None;
    while (!cancel_.load()) {
        double elapsed = std::chrono::duration<double>(clock::now() - t_start_).count();
        why = limit_reached(limits, done, elapsed, noise);
        if (why != StopReason::None) break;
        uint64_t n = pass_spp;
        if (target > 0) n = std::min(n, target - done);
        // Size the pass to end near the time limit, from the measured cost per sample.
        if (time_limit > 0.0 && seconds_per_spp > 0.0) {
            double fit = std::floor((time_limit - elapsed) / seconds_per_spp);
            n = std::max<uint64_t>(1, std::min<uint64_t>(n, static_cast<uint64_t>(std::max(1.0, fit))));
        }
        auto t0 = clock::now();
        if (settings_.adaptive.enabled && done >= warm_up) {
            // Adaptive: the pass's samples go by the published state (means and variances).
            const std::shared_ptr<const FilmSnapshot> snap = published();
            std::vector<uint32_t> extra = adaptive_allocation(*snap, n, settings_.adaptive, passes_.load());
            render_pass(0, 0, &extra);
        } else {
            // Uniform passes end exactly at the adaptive warm-up count.
            if (settings_.adaptive.enabled) n = std::min<uint64_t>(n, warm_up - done);
            render_pass(done, done + n);
        }
        if (cancel_.load()) break;  // a partial pass is not published as complete
        double dt = std::chrono::duration<double>(clock::now() - t0).count();
        seconds_per_spp = dt / static_cast<double>(n);
        done += n;
        publish(passes_.load() + 1);  // visible before the counters say the pass is done
        spp_done_ = done;
        ++passes_;
        pass_spp = std::min<uint64_t>(2 * pass_spp, settings_.max_pass_spp);
        if (settings_.noise_target > 0.0) {
            const std::shared_ptr<const FilmSnapshot> snap = published();
            if (snap->min_spp >= 4) noise = estimate_noise(*snap).rel_noise;
        }
    }
    // A finished render publishes its last image once more with the guides of all its samples
    // (the image is the same; its guides may be from up to half the samples).
    if (!cancel_.load() && passes_.load() > 0 && guides_spp_ < done) publish(passes_.load(), true);
    stop_reason_ = cancel_.load() ? StopReason::None : why;
    finished_ = !cancel_.load();
    seconds_ = std::chrono::duration<double>(clock::now() - t_start_).count();
    running_ = false;
}

void RenderSession::render_pass(uint64_t spp_begin, uint64_t spp_end, const std::vector<uint32_t>* extra) {
    const int w = settings_.width, h = settings_.height, ts = settings_.tile_size;
    const int tiles_x = (w + ts - 1) / ts, tiles_y = (h + ts - 1) / ts;
    const int n_tiles = tiles_x * tiles_y;
    const int threads = settings_.threads > 0 ? settings_.threads : omp_get_num_procs();
    const PathIntegrator integrator(*scene_, settings_.integrator, &camera_.origin());
    const DebugView view = settings_.integrator.debug_view;
    const bool debug = is_surface_debug_view(view);
    const float spread = camera_.pixel_spread();

#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int tile = 0; tile < n_tiles; ++tile) {
        if (cancel_.load(std::memory_order_relaxed)) continue;
        Sampler sampler(settings_.integrator.sampler, settings_.seed);
        TraceCounters counters;
        uint64_t samples_total = 0, invalid_total = 0;
        const int x0 = (tile % tiles_x) * ts, y0 = (tile / tiles_x) * ts;
        const int x1 = std::min(x0 + ts, w), y1 = std::min(y0 + ts, h);
        for (int y = y0; y < y1; ++y) {
            if (cancel_.load(std::memory_order_relaxed)) break;
            for (int x = x0; x < x1; ++x) {
                const uint64_t pixel_index = static_cast<uint64_t>(y) * static_cast<uint64_t>(w) + x;
                // Each pixel continues its own sample sequence: after a cancelled pass (a
                // continued film) some pixels already have the first samples of this one.
                const uint64_t have = film_.pixel(x, y).count;
                uint64_t s_begin = std::max(spp_begin, have), s_end = spp_end;
                if (extra) {  // adaptive
                    s_begin = have;
                    s_end = s_begin + (*extra)[pixel_index];
                }
                s_begin = std::min(s_begin, s_end);
                for (uint64_t s = s_begin; s < s_end; ++s) {
                    sampler.start(pixel_index, s, 0);
                    Vec2 u_pix = sampler.get2d();
                    Vec2 u_lens = sampler.get2d();
                    Ray ray = camera_.generate_ray(static_cast<float>(x) + u_pix.x,
                                                   static_cast<float>(y) + u_pix.y, u_lens);
                    sampler.set_dimension(PathIntegrator::kFirstDimension);
                    AovSample guide;
                    Vec3 L = debug ? debug_view_color(*scene_, view, ray, sampler, spread)
                                   : integrator.li(ray, sampler, counters, &guide);
                    if (!is_finite(L)) {
                        ++invalid_total;
                        {
                            std::lock_guard<std::mutex> lock(invalid_mutex_);
                            if (invalid_list_.size() < 16) invalid_list_.push_back({x, y, s});
                        }
                        L = Vec3(0.0f);  // counted and reported, recorded as black
                    }
                    film_.add_sample(x, y, L, &guide);
                }
                samples_total += s_end - s_begin;
            }
        }
        // Progress is visible per tile, not only per pass.
        rays_.fetch_add(counters.rays, std::memory_order_relaxed);
        pixel_samples_.fetch_add(samples_total, std::memory_order_relaxed);
        invalid_.fetch_add(invalid_total, std::memory_order_relaxed);
    }
}

}  // namespace ptcr
