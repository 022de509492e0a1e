#include "ui/denoise_worker.h"

#include <chrono>

#include "ui/thread_priority.h"

namespace ptcr::ui {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

std::vector<float> denoise_image(const FilmSnapshot& film, const ViewDenoiseSettings& s, Denoiser& denoiser) {
    switch (s.mode) {
    case DenoiseMode::Off: return film.rgb;
    case DenoiseMode::Median: return median_3x3(film.rgb, film.width, film.height, s.params.strength);
    case DenoiseMode::ATrous: return denoiser.run(film, s.params);
    }
    return film.rgb;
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
            auto out = std::make_shared<FilmSnapshot>();
            out->width = in.width, out->height = in.height, out->passes = in.passes, out->sampler = in.sampler;
            out->variance = in.variance, out->counts = in.counts;
            out->min_spp = in.min_spp, out->mean_spp = in.mean_spp;
            out->rgb = denoise_image(in, job.settings, denoiser_);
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
