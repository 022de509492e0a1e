#pragma once
// Helpers shared by the render controller tests: polling with a timeout and small settings.
#include <chrono>
#include <thread>

#include "ui/render_controller.h"

namespace ptcr::ui::test {

/// Polls until `pred` holds or `seconds` pass; false on timeout.
template <class F>
bool wait_for(F pred, double seconds = 60.0) {
    auto t0 = std::chrono::steady_clock::now();
    while (!pred()) {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
}

/// Cheap settings: 8 spp in passes of 4, one thread, 3 bounces.
inline ViewRenderSettings small_settings() {
    ViewRenderSettings s;
    s.max_spp = 8;
    s.max_pass_spp = 4;
    s.threads = 1;
    s.integrator.max_bounces = 3;
    return s;
}

}  // namespace ptcr::ui::test
