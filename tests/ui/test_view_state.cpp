// The viewer's plain state (GL-free, ImGui-free): render_change agrees with what the render
// controller really does (continue the image or restart it) for every field the panels edit,
// and the UI frame clock leaves the warm-up frames out of its times.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>

#include "engine/builtin_scenes.h"
#include "ui/frame_times.h"
#include "ui/render_controller.h"
#include "ui/view_state.h"
#include "controller_test_util.h"

using namespace ptcr;
using namespace ptcr::ui;
using ptcr::ui::test::small_settings;
using ptcr::ui::test::wait_for;

TEST_CASE("render_change says whether the render controller continues or restarts", "[viewer]") {
    RenderController rc;
    auto scene = std::make_shared<const SceneDesc>(make_cornell_box());
    ViewState view;
    view.rs = small_settings();
    // As App::sync_render sends the view state: the resolution scaled, the settings, the pause.
    auto send = [&] {
        const int w = 32, h = 24;
        rc.set_resolution(std::max(1, int(std::lround(w * view.resolution_scale))),
                          std::max(1, int(std::lround(h * view.resolution_scale))));
        rc.set_settings(view.rs);
        rc.set_paused(view.paused);
    };
    rc.set_camera(scene->cameras.front());
    send();
    rc.set_scene(scene, 1);
    REQUIRE(wait_for([&] { return rc.idle(); }));

    struct Case {
        const char* name;
        std::function<void(ViewState&)> change;
    };
    const Case cases[] = {
        {"max spp", [](ViewState& v) { v.rs.max_spp += 8; }},
        {"samples per pass", [](ViewState& v) { v.rs.max_pass_spp = 2; }},
        {"max seconds", [](ViewState& v) { v.rs.max_seconds = 600.0; }},
        {"noise target", [](ViewState& v) { v.rs.target_noise = 0.5; }},
        {"threads", [](ViewState& v) { v.rs.threads = 2; }},
        {"preview size", [](ViewState& v) { v.rs.preview_divisor = 4; }},
        {"pause", [](ViewState& v) { v.paused = true; }},
        {"resume", [](ViewState& v) { v.paused = false; }},
        {"bounces", [](ViewState& v) { v.rs.integrator.max_bounces = 2; }},
        {"sampler", [](ViewState& v) { v.rs.integrator.sampler = SamplerKind::Sobol; }},
        {"debug view", [](ViewState& v) { v.rs.integrator.debug_view = DebugView::Albedo; }},
        {"seed", [](ViewState& v) { v.rs.seed = 7; }},
        {"adaptive", [](ViewState& v) { v.rs.adaptive = true; }},
        {"BVH", [](ViewState& v) { v.rs.use_bvh = false; }},
        {"resolution scale", [](ViewState& v) { v.resolution_scale = 0.5f; }},
        {"exposure", [](ViewState& v) { v.disp.exposure_ev = 2.0f; }},
        {"frame-rate cap", [](ViewState& v) { v.fps_cap = 30; }},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        const ViewState before = view;
        c.change(view);
        const RenderChange want = render_change(before, view);
        const RenderStats s0 = rc.stats();
        const uint64_t request = rc.request();
        send();
        REQUIRE(wait_for([&] { return rc.idle(); }));
        const RenderStats s1 = rc.stats();
        INFO("render_change: " << render_change_name(want));
        if (want == RenderChange::None) {
            CHECK(rc.request() == request);  // nothing was posted
        } else if (want == RenderChange::Continues) {
            CHECK(s1.restarts == s0.restarts);
            CHECK(s1.continues > s0.continues);
        } else {
            CHECK(s1.restarts > s0.restarts);
        }
    }
}

TEST_CASE("The UI frame clock leaves out the warm-up frames and keeps the recent ones", "[viewer]") {
    using Clock = FrameClock::Clock;
    FrameClock clock;
    Clock::time_point t = Clock::now();
    clock.start(t);
    for (uint64_t f = 0; f < FrameClock::kWarmUpFrames + 300; ++f) {
        clock.begin_frame(t);
        CHECK(clock.frame_dt == Approx(f == 0 ? 0.0 : 0.016).margin(1e-9));
        clock.end_frame(t + std::chrono::milliseconds(4), t + std::chrono::milliseconds(16));
        t += std::chrono::milliseconds(16);
    }
    CHECK(clock.times.all_work_ms.size() == 300);
    CHECK(clock.times.work_ms.size() == FrameTimes::kRecent);
    CHECK(clock.times.mean(clock.times.work_ms) == Approx(4.0f));
    CHECK(clock.times.mean(clock.times.frame_ms) == Approx(16.0f));
    CHECK(clock.times.summary() == "300 frames: mean 4.0 ms, median 4.0 ms, 95% 4.0 ms, max 4.0 ms");
    CHECK(FrameTimes{}.summary() == "no frames");
    CHECK(clock.seconds_since_start(t) == Approx(0.016 * double(FrameClock::kWarmUpFrames + 300)));
}
