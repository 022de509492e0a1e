#pragma once
// The UI thread's frame timing: the loop's clock (frame_dt for fly mode, the frame-rate cap's
// reference) and the recent and whole-run frame times (Statistics panel, menu bar, the exit
// summary). GL-free and ImGui-free (ptcr_view_core).
#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace ptcr::ui {

/// Frame timings of the UI thread (milliseconds).
struct FrameTimes {
    static constexpr size_t kRecent = 240;  ///< frames kept in work_ms and frame_ms
    std::deque<float> work_ms;   ///< CPU time of a frame before the swap, excluding the cap's sleep
    std::deque<float> frame_ms;  ///< time between frames
    std::vector<float> all_work_ms;  ///< every frame of the run, for the exit summary
    void add(float work, float frame);
    /// "N frames: mean M ms, median P50 ms, 95% P95 ms, max X ms" over every frame of the run
    /// ("no frames" before the first).
    std::string summary() const;
    float mean(const std::deque<float>& v) const;  ///< 0 when empty
    float max(const std::deque<float>& v) const;   ///< 0 when empty
};

/// The main loop's clock: call start() once, then begin_frame() at the start and end_frame()
/// at the end of every frame.
struct FrameClock {
    using Clock = std::chrono::steady_clock;
    /// Frames not timed at the start of a run (they compile shaders and build fonts).
    static constexpr uint64_t kWarmUpFrames = 10;

    FrameTimes times;
    uint64_t frames = 0;              ///< frames ended so far
    Clock::time_point start_time;     ///< of the run
    Clock::time_point frame_start;    ///< of the current frame
    Clock::time_point last_frame_end;
    double frame_dt = 0.0;            ///< seconds between the starts of the last two frames

    void start(Clock::time_point now);
    void begin_frame(Clock::time_point now);
    /// `work_end`: when the frame's work was done (before the cap's sleep); `now`: after it.
    /// Adds the frame to `times` after the warm-up frames.
    void end_frame(Clock::time_point work_end, Clock::time_point now);
    double seconds_since_start(Clock::time_point now) const;
};

}  // namespace ptcr::ui
