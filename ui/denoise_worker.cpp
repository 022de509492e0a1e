#include "ui/denoise_worker.h"

#include <chrono>

#include "ui/thread_priority.h"

namespace ptcr::ui {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

void denoise_image(const FilmSnapshot& film, const ViewDenoiseSettings& s, Denoiser& denoiser, std::vector<float>& out) {
    switch (s.mode) {
    case DenoiseMode::Off: out = film.rgb; return;
    case DenoiseMode::Median: out = median_3x3(film.rgb, film.width, film.height, s.params.strength); return;
    case DenoiseMode::ATrous: denoiser.run(film, s.params, out); return;
    }
    out = film.rgb;
}

std::shared_ptr<FilmSnapshot> DenoiseWorker::recycled_output() {
    // One the display has let go of (only the pool holds it): its arrays keep their capacity,
    // so filling it touches no fresh memory (page faults cost more than the filter here).
    for (const auto& p : pool_)
        if (p.use_count() == 1) return p;
    pool_.push_back(std::make_shared<FilmSnapshot>());
    if (pool_.size() > 4) pool_.erase(pool_.begin());  // all in use: let the oldest go
    return pool_.back();
}

DenoiseWorker::DenoiseWorker(int worker_nice) : worker_nice_(worker_nice) {
    thread_ = std::thread([this] { loop(); });
}

DenoiseWorker::~DenoiseWorker() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void DenoiseWorker::submit(DenoiseJob job) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        pending_ = std::move(job);
    }
    wake_.notify_all();
}

void DenoiseWorker::clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.reset();
    result_.reset();
}

std::optional<DenoiseResult> DenoiseWorker::take_result() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::optional<DenoiseResult> r = std::move(result_);
    result_.reset();
    return r;
}

bool DenoiseWorker::busy() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pending_.has_value() || running_job_ || result_.has_value();
}

void DenoiseWorker::loop() {
    lower_this_thread_priority(worker_nice_);
    for (;;) {
        DenoiseJob job;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [&] { return quit_ || pending_.has_value(); });
            if (quit_) return;
            job = std::move(*pending_);
            pending_.reset();
            running_job_ = true;
        }
        DenoiseResult r;
        r.tag = job.tag;
        if (job.film && job.film->width > 0 && job.film->height > 0) {
            const FilmSnapshot& in = *job.film;
            const auto t0 = Clock::now();
            // The raw snapshot's figures with the denoised colours; not its guides, which the
            // display does not need (half the snapshot's size).
            std::shared_ptr<FilmSnapshot> out = recycled_output();
            out->width = in.width, out->height = in.height, out->passes = in.passes, out->sampler = in.sampler;
            out->variance = in.variance, out->counts = in.counts;
            out->min_spp = in.min_spp, out->mean_spp = in.mean_spp;
            denoise_image(in, job.settings, denoiser_, out->rgb);
            r.seconds = seconds_since(t0);
            r.spp = in.min_spp;
            r.film = std::move(out);
        }
        std::lock_guard<std::mutex> lock(mutex_);
        running_job_ = false;
        if (r.film) result_ = std::move(r);
    }
}

}  // namespace ptcr::ui
