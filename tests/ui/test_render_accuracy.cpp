// The viewer's accuracy controls, GL-free on the render controller: pause and resume continue
// the same accumulation (the image equals an uninterrupted render), the noise target and the
// spp and time limits stop the render and say which one did, the noise history, and denoising
// that never restarts rendering and runs on a doubling schedule.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <thread>

#include "engine/builtin_scenes.h"
#include "renderer/integrator/aov.h"
#include "renderer/integrator/camera.h"
#include "renderer/session/denoise.h"
#include "ui/render_controller.h"
#include "controller_test_util.h"

using namespace ptcr;
using namespace ptcr::ui;
using ptcr::ui::test::small_settings;
using ptcr::ui::test::wait_for;
using Clock = std::chrono::steady_clock;

namespace {

/// A controller rendering the Cornell box at w x h.
void start(RenderController& rc, const ViewRenderSettings& s, int w, int h) {
    static const auto scene = std::make_shared<const SceneDesc>(make_cornell_box());
    rc.set_settings(s);
    rc.set_camera(scene->cameras.front());
    rc.set_resolution(w, h);
    rc.set_scene(scene, 1);
}

bool done(const RenderController& rc) { return rc.idle() && rc.image().request == rc.request(); }

}  // namespace

TEST_CASE("Pausing and resuming continues the accumulation and equals an uninterrupted render", "[viewer]") {
    ViewRenderSettings s = small_settings();
    s.max_spp = 256;
    s.max_pass_spp = 1;  // many short passes, so that the pause comes in the middle
    const int w = 48, h = 32;

    RenderController whole;
    start(whole, s, w, h);
    REQUIRE(wait_for([&] { return done(whole); }));
    const auto reference = whole.image().film;
    REQUIRE(reference->min_spp == 256);

    RenderController rc;
    start(rc, s, w, h);
    REQUIRE(wait_for([&] { auto i = rc.image(); return i.film && !i.preview && i.film->min_spp >= 2; }));
    rc.set_paused(true);
    REQUIRE(wait_for([&] { return done(rc); }));
    const RenderStats paused = rc.stats();
    REQUIRE(paused.spp < 256);  // the pause came before the end
    CHECK(paused.stop_reason == StopReason::Paused);
    CHECK_FALSE(paused.finished);
    const size_t history_at_pause = rc.noise_history().size();

    rc.set_paused(false);
    // The first image after resuming is not a preview and goes on from the paused count.
    REQUIRE(wait_for([&] { return rc.image().serial != 0 && rc.stats().spp > paused.spp; }));
    CHECK_FALSE(rc.image().preview);
    REQUIRE(wait_for([&] { return done(rc); }));
    const RenderStats st = rc.stats();
    CHECK(st.restarts == paused.restarts);
    CHECK(st.continues == paused.continues + 1);
    CHECK(st.passes > paused.passes);
    CHECK(st.seconds >= paused.seconds);
    CHECK(st.stop_reason == StopReason::SppLimit);
    CHECK(rc.noise_history().size() > history_at_pause);
    // Each pixel continued its own sample sequence: the same image as without the pause.
    const auto film = rc.image().film;
    REQUIRE(film->min_spp == 256);
    CHECK(film->rgb == reference->rgb);
    CHECK(film->variance == reference->variance);
}

TEST_CASE("Raising the spp limit of a finished render continues it; a camera move restarts", "[viewer]") {
    RenderController rc;
    ViewRenderSettings s = small_settings();
    start(rc, s, 32, 24);
    REQUIRE(wait_for([&] { return done(rc); }));
    const RenderStats a = rc.stats();
    CHECK(a.finished);
    CHECK(a.stop_reason == StopReason::SppLimit);
    CHECK(a.spp == 8);

    s.max_spp = 16;
    rc.set_settings(s);
    REQUIRE(wait_for([&] { return done(rc); }));
    const RenderStats b = rc.stats();
    CHECK(b.spp == 16);
    CHECK(b.restarts == a.restarts);
    CHECK(b.passes > a.passes);

    CameraDesc cam = make_cornell_box().cameras.front();
    cam.position.x += 0.01;
    rc.set_camera(cam);
    REQUIRE(wait_for([&] { return done(rc); }));
    CHECK(rc.stats().restarts == b.restarts + 1);
    CHECK(rc.stats().spp == 16);
}

TEST_CASE("A noise target stops the render at the first pass that reaches it", "[viewer]") {
    RenderController rc;
    ViewRenderSettings s = small_settings();
    s.max_spp = 0;
    s.max_seconds = 60.0;  // only a safety net
    s.max_pass_spp = 2;
    s.target_noise = 0.07;
    start(rc, s, 32, 24);
    REQUIRE(wait_for([&] { return done(rc); }));
    const RenderStats st = rc.stats();
    CHECK(st.finished);
    CHECK(st.stop_reason == StopReason::NoiseTarget);
    const auto film = rc.image().film;
    REQUIRE(film);
    CHECK_FALSE(rc.image().preview);
    const double err = relative_standard_error(*film);
    CHECK(err <= s.target_noise);
    CHECK(st.relative_error == err);

    // The history: a point per full-resolution pass the controller saw (passes shorter than
    // its 5 ms poll can be merged), in time and spp order; its last point is the shown image's
    // estimate, the one before was still above the target.
    const std::vector<NoiseSample> hist = rc.noise_history();
    REQUIRE(hist.size() >= 2);
    CHECK(hist.size() <= st.passes);
    for (size_t i = 1; i < hist.size(); ++i) {
        CHECK(hist[i].seconds >= hist[i - 1].seconds);
        CHECK(hist[i].spp > hist[i - 1].spp);
    }
    CHECK(hist.back().error == err);
    CHECK(hist.back().spp == Approx(double(film->min_spp)));
    if (hist[hist.size() - 2].spp >= 4) CHECK(hist[hist.size() - 2].error > s.target_noise);
    // The noise falls roughly as 1/sqrt(spp) from the first point with 4 spp to the end.
    size_t k = 0;
    while (hist[k].spp < 4) ++k;
    REQUIRE(k + 1 < hist.size());
    const NoiseSample& first = hist[k];
    INFO("from " << first.error << " at " << first.spp << " spp to " << hist.back().error << " at " << hist.back().spp);
    const double predicted = first.error * std::sqrt(first.spp / hist.back().spp);
    CHECK(hist.back().error == Approx(predicted).epsilon(0.5));
}

TEST_CASE("A time limit stops the render and says so", "[viewer]") {
    RenderController rc;
    ViewRenderSettings s = small_settings();
    s.max_spp = 0;
    s.max_seconds = 0.3;
    start(rc, s, 32, 24);
    REQUIRE(wait_for([&] { return done(rc); }));
    CHECK(rc.stats().stop_reason == StopReason::TimeLimit);
    CHECK(rc.stats().seconds >= 0.3);
    CHECK(rc.stats().finished);
}

TEST_CASE("Denoise settings change the shown image without restarting the render", "[viewer]") {
    RenderController rc;
    ViewRenderSettings s = small_settings();
    s.max_spp = 16;
    start(rc, s, 48, 32);
    REQUIRE(wait_for([&] { return done(rc); }));
    const auto raw = rc.image().film;
    const uint64_t restarts = rc.stats().restarts, passes = rc.stats().passes;
    CHECK_FALSE(rc.image().denoised);
    CHECK(rc.stats().denoised_spp == 0);

    ViewDenoiseSettings d;
    d.mode = DenoiseMode::ATrous;
    uint64_t serial = rc.image().serial;
    rc.set_denoise(d);
    CHECK(rc.request() == rc.image().request);  // not a render request
    REQUIRE(wait_for([&] { return done(rc) && rc.image().serial != serial; }));
    DisplayImage a = rc.image();
    CHECK(a.denoised);
    CHECK(rc.stats().denoised_spp == 16);
    CHECK(a.film->rgb != raw->rgb);
    CHECK(a.film->rgb == denoise(*raw, d.params));  // with the film's own guides

    d.params.strength = 0.5f;
    serial = a.serial;
    rc.set_denoise(d);
    REQUIRE(wait_for([&] { return done(rc) && rc.image().serial != serial; }));
    DisplayImage b = rc.image();
    CHECK(b.denoised);
    CHECK(b.film->rgb != a.film->rgb);

    d.mode = DenoiseMode::Median;
    d.params.strength = 1.0f;
    serial = b.serial;
    rc.set_denoise(d);
    REQUIRE(wait_for([&] { return done(rc) && rc.image().serial != serial; }));
    CHECK(rc.image().film->rgb == median_3x3(raw->rgb, raw->width, raw->height, 1.0f));

    d.mode = DenoiseMode::Off;
    serial = rc.image().serial;
    rc.set_denoise(d);
    REQUIRE(wait_for([&] { return done(rc) && rc.image().serial != serial; }));
    CHECK_FALSE(rc.image().denoised);
    CHECK(rc.image().film->rgb == raw->rgb);
    CHECK(rc.stats().denoised_spp == 0);

    // None of it re-rendered anything.
    CHECK(rc.stats().restarts == restarts);
    CHECK(rc.stats().passes == passes);
}

TEST_CASE("While rendering, denoising follows a doubling spp schedule, not every pass", "[viewer]") {
    RenderController rc;
    ViewDenoiseSettings d;
    d.mode = DenoiseMode::ATrous;
    d.params.iterations = 2;
    rc.set_denoise(d);
    ViewRenderSettings s = small_settings();
    s.max_spp = 64;
    s.max_pass_spp = 1;
    start(rc, s, 32, 24);
    REQUIRE(wait_for([&] { return done(rc); }));
    const RenderStats st = rc.stats();
    CHECK(st.passes == 64);
    CHECK(rc.image().denoised);
    CHECK(st.denoised_spp == 64);  // the finished image is denoised
    // Submitted at 1, 2, 4... 64 spp and once more at the end at most: 8 runs for 64 passes.
    CHECK(st.denoise_runs >= 1);
    CHECK(st.denoise_runs <= 8);
}
