// The viewer's GL-free render control: preview then full resolution, restarts on change, no
// re-bake for camera moves, baking off the caller's thread, and the noise estimate.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <thread>

#include "engine/builtin_scenes.h"
#include "engine/mesh_shapes.h"
#include "ui/camera_controller.h"
#include "renderer/session/error_metrics.h"
#include "ui/render_controller.h"
#include "ui/scene_version.h"
#include "controller_test_util.h"

using namespace ptcr;
using namespace ptcr::ui;
using ptcr::ui::test::small_settings;
using ptcr::ui::test::wait_for;
using Clock = std::chrono::steady_clock;

namespace {

std::shared_ptr<const SceneDesc> cornell() { return std::make_shared<const SceneDesc>(make_cornell_box()); }

/// A scene with one big triangle mesh, so that baking takes a noticeable time.
std::shared_ptr<const SceneDesc> heavy_scene(int rows) {
    SceneDesc s = make_cornell_box();
    MeshDesc m;
    m.name = "grid";
    for (int y = 0; y <= rows; ++y)
        for (int x = 0; x <= rows; ++x)
            m.positions.push_back(Vec3(0.1f + 0.3f * x / rows, 0.1f + 0.3f * y / rows, 0.2f + 0.01f * std::sin(float(x * y))));
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < rows; ++x) {
            uint32_t a = y * (rows + 1) + x, b = a + 1, c = a + rows + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    ObjectDesc o;
    o.name = "grid";
    o.mesh = s.add_mesh(std::move(m));
    s.add_object(o);
    return std::make_shared<const SceneDesc>(std::move(s));
}

}  // namespace

TEST_CASE("Render controller shows a 1/8 preview first, then the full resolution", "[viewer]") {
    RenderController rc;
    auto scene = cornell();
    rc.set_settings(small_settings());
    rc.set_camera(scene->cameras.front());
    rc.set_resolution(96, 64);
    rc.set_scene(scene, 1);
    // The first image of the request is the preview at 1/8 size.
    REQUIRE(wait_for([&] { return rc.image().film != nullptr; }));
    DisplayImage first = rc.image();
    CHECK(first.preview);
    CHECK(first.film->width == 12);
    CHECK(first.film->height == 8);
    // Then the full resolution, refined up to max_spp.
    REQUIRE(wait_for([&] { return rc.idle(); }));
    DisplayImage last = rc.image();
    CHECK_FALSE(last.preview);
    CHECK(last.film->width == 96);
    CHECK(last.film->height == 64);
    CHECK(last.film->min_spp == 8);
    RenderStats st = rc.stats();
    CHECK(st.finished);
    CHECK(st.bakes == 1);
    CHECK(st.spp == 8);
    CHECK(st.relative_error > 0.0);
}

TEST_CASE("Camera moves restart without re-baking and a new scene version re-bakes", "[viewer]") {
    RenderController rc;
    auto scene = cornell();
    rc.set_settings(small_settings());
    CameraDesc cam = scene->cameras.front();
    rc.set_camera(cam);
    rc.set_resolution(64, 48);
    rc.set_scene(scene, 7);
    REQUIRE(wait_for([&] { return rc.idle(); }));
    const uint64_t restarts = rc.stats().restarts;

    cam.position.x += 0.05;
    rc.set_camera(cam);
    const uint64_t req = rc.request();
    // The first image rendered for the new camera is a preview, and the render starts over.
    REQUIRE(wait_for([&] { return rc.image().request == req; }));
    CHECK(rc.image().preview);
    REQUIRE(wait_for([&] { return rc.idle(); }));
    CHECK(rc.image().request == req);
    CHECK(rc.stats().restarts > restarts);
    CHECK(rc.stats().bakes == 1);

    // The same version again is ignored; a new version is baked.
    rc.set_scene(scene, 7);
    CHECK(rc.request() == req);
    rc.set_scene(scene, 8);
    REQUIRE(wait_for([&] { return rc.idle() && rc.image().request == rc.request(); }));
    CHECK(rc.stats().bakes == 2);
    uint64_t v = 0;
    CHECK(rc.baked_scene(&v) != nullptr);
    CHECK(v == 8);

    // Changing the BVH option re-bakes too (brute force must give the same kind of image).
    ViewRenderSettings s = small_settings();
    s.use_bvh = false;
    rc.set_settings(s);
    REQUIRE(wait_for([&] { return rc.idle() && rc.image().request == rc.request(); }));
    CHECK(rc.stats().bakes == 3);
}

TEST_CASE("Baking runs on the worker: the caller never waits and keeps the old image", "[viewer]") {
    RenderController rc;
    auto scene = cornell();
    rc.set_settings(small_settings());
    rc.set_camera(scene->cameras.front());
    rc.set_resolution(64, 48);
    rc.set_scene(scene, 1);
    REQUIRE(wait_for([&] { return rc.idle(); }));
    const auto old_film = rc.image().film;

    auto heavy = heavy_scene(400);  // 320k triangles
    auto t0 = Clock::now();
    rc.set_scene(heavy, 2);
    double worst_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    bool saw_baking = false;
    CameraDesc cam = scene->cameras.front();
    // Until the new version is baked, the UI keeps posting camera moves and reading state.
    auto baked_version = [&] {
        uint64_t v = 0;
        rc.baked_scene(&v);
        return v;
    };
    while (baked_version() != 2) {
        auto t = Clock::now();
        RenderStats st = rc.stats();
        saw_baking |= st.baking;
        if (st.baking) {
            // While baking, the image on screen is the old one.
            CHECK(rc.image().film == old_film);
        }
        cam.position.y += 1e-4;  // the UI keeps posting camera moves
        rc.set_camera(cam);
        worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(Clock::now() - t).count());
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        if (std::chrono::duration<double>(Clock::now() - t0).count() > 60) break;
    }
    REQUIRE(wait_for([&] { return rc.idle() && rc.image().request == rc.request(); }));
    CHECK(rc.image().film != old_film);
    CHECK(saw_baking);
    CHECK(rc.stats().last_bake_seconds > 0.0);
    // Posting requests and reading state takes no more than a few milliseconds even while a
    // bake of ~0.1-1 s runs (generous bound for a loaded 2-core machine).
    CHECK(worst_ms < 50.0);
    CHECK(baked_version() == 2);
}

TEST_CASE("Pausing keeps the image and stops rendering and resuming renders again", "[viewer]") {
    RenderController rc;
    auto scene = cornell();
    ViewRenderSettings s = small_settings();
    s.max_spp = 0;  // unlimited: only pausing stops it
    rc.set_settings(s);
    rc.set_camera(scene->cameras.front());
    rc.set_resolution(64, 48);
    rc.set_scene(scene, 1);
    REQUIRE(wait_for([&] { auto i = rc.image(); return i.film && !i.preview; }));
    rc.set_paused(true);
    REQUIRE(wait_for([&] { return rc.idle(); }));
    CHECK(rc.stats().paused);
    CHECK_FALSE(rc.stats().rendering);
    const uint64_t serial = rc.image().serial;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    CHECK(rc.image().serial == serial);
    CHECK(rc.image().film != nullptr);
    rc.set_paused(false);
    REQUIRE(wait_for([&] { return rc.image().serial != serial; }));
}

TEST_CASE("Relative standard error of a film follows the per-pixel variance", "[viewer]") {
    FilmSnapshot f;
    f.width = 4;
    f.height = 1;
    f.rgb.assign(12, 0.5f);
    f.variance.assign(4, 0.01f);  // std error 0.1 on a luminance of 0.5: about 20 %
    CHECK(relative_standard_error(f) == Approx(std::sqrt(0.01 / (0.25 + kRelMseEpsilon))).epsilon(1e-5));
    f.variance = {0.04f, 0.0f, 0.0f, 0.0f};  // the RMS over pixels: sqrt(mean)
    CHECK(relative_standard_error(f) == Approx(std::sqrt(0.04 / (0.25 + kRelMseEpsilon) / 4.0)).epsilon(1e-5));
    f.variance.assign(4, 0.0f);
    CHECK(relative_standard_error(f) == 0.0);
}

TEST_CASE("Scene versions of different documents never collide and decode to what built them", "[viewer]") {
    const ui::SceneVersion a{3, 17}, b{4, 17}, c{3, 18};
    CHECK(a.key() != b.key());
    CHECK(a.key() != c.key());
    CHECK(ui::SceneVersion::from_key(a.key()) == a);
    CHECK(ui::SceneVersion::from_key(b.key()).generation == 4);
    // The largest edit version a document can have still decodes to its own document.
    const ui::SceneVersion last{5, ui::SceneVersion::kEditMask};
    CHECK(ui::SceneVersion::from_key(last.key()) == last);
    CHECK(last.key() < ui::SceneVersion{6, 0}.key());
}
