#include "ui/frame_times.h"

#include <algorithm>
#include <cstdio>

namespace ptcr::ui {

void FrameTimes::add(float work, float frame) {
    all_work_ms.push_back(work);
    work_ms.push_back(work);
    frame_ms.push_back(frame);
    while (work_ms.size() > kRecent) work_ms.pop_front();
    while (frame_ms.size() > kRecent) frame_ms.pop_front();
}

std::string FrameTimes::summary() const {
    if (all_work_ms.empty()) return "no frames";
    std::vector<float> v = all_work_ms;
    std::sort(v.begin(), v.end());
    double sum = 0.0;
    for (float x : v) sum += double(x);
    char buf[200];
    std::snprintf(buf, sizeof buf, "%zu frames: mean %.1f ms, median %.1f ms, 95%% %.1f ms, max %.1f ms", v.size(),
                  sum / double(v.size()), double(v[v.size() / 2]), double(v[v.size() * 95 / 100]), double(v.back()));
    return buf;
}

float FrameTimes::mean(const std::deque<float>& v) const {
    if (v.empty()) return 0.0f;
    float s = 0.0f;
    for (float x : v) s += x;
    return s / static_cast<float>(v.size());
}

float FrameTimes::max(const std::deque<float>& v) const {
    float m = 0.0f;
    for (float x : v) m = std::max(m, x);
    return m;
}

void FrameClock::start(Clock::time_point now) { start_time = last_frame_end = frame_start = now; }

void FrameClock::begin_frame(Clock::time_point now) {
    frame_dt = std::chrono::duration<double>(now - frame_start).count();
    frame_start = now;
}

void FrameClock::end_frame(Clock::time_point work_end, Clock::time_point now) {
    const float work = std::chrono::duration<float, std::milli>(work_end - frame_start).count();
    const float total = std::chrono::duration<float, std::milli>(now - last_frame_end).count();
    last_frame_end = now;
    if (++frames > kWarmUpFrames) times.add(work, total);
}

double FrameClock::seconds_since_start(Clock::time_point now) const {
    return std::chrono::duration<double>(now - start_time).count();
}

}  // namespace ptcr::ui
