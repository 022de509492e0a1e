// The selection outline's mask (ui/selection_mask.h): which pixels see the selected object first.
// Checked against geometry: the projected area of a sphere, image orientation (left/top stay
// left/top), occlusion by an object in front, cancellation, and the asynchronous worker.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <thread>

#include "renderer/scene/render_scene.h"
#include "ui/selection_mask.h"

using namespace ptcr;
using namespace ptcr::ui;

namespace {

ObjectDesc sphere(const char* name, Vec3d centre, double radius) {
    ObjectDesc o;
    o.name = name;
    o.shape = ShapeKind::Sphere;
    o.transform = compose_trs(centre, Vec3d(0.0), Vec3d(radius));
    return o;
}

std::shared_ptr<const RenderScene> bake(const SceneDesc& s) {
    Diagnostics d;
    auto scene = RenderScene::bake(s, BakeOptions{}, d);
    REQUIRE_FALSE(d.has_errors());
    REQUIRE(scene);
    return scene;
}

CameraDesc camera_at_z(double z) {
    CameraDesc c;
    c.position = Vec3d(0.0, 0.0, z);
    c.target = Vec3d(0.0);
    c.vfov_deg = 45.0;
    return c;
}

size_t covered(const SelectionMaskImage& m) {
    size_t n = 0;
    for (uint8_t v : m.pixels) n += v != 0;
    return n;
}

}  // namespace

TEST_CASE("selection mask: a sphere covers its projected disk", "[viewer][outline]") {
    SceneDesc s;
    s.add_object(sphere("ball", Vec3d(0.0), 1.0));
    auto scene = bake(s);
    const int w = 300, h = 200;
    SelectionMaskImage m;
    REQUIRE(trace_selection_mask(*scene, camera_at_z(5.0), w, h, 0, m));
    REQUIRE(m.width == w);
    REQUIRE(m.height == h);
    // A sphere of radius r at distance d projects to a disk of radius tan(asin(r/d)) on the
    // image plane at unit distance.
    const double rho = std::tan(std::asin(1.0 / 5.0)) / std::tan(glm::radians(22.5)) * (h / 2.0);
    const double area = M_PI * rho * rho;
    CHECK(std::fabs(double(covered(m)) - area) < 0.02 * area);
    // Centred: the bounding rectangle is the disk's.
    CHECK(std::abs((m.x0 + m.x1) - w) <= 2);
    CHECK(std::abs((m.y0 + m.y1) - h) <= 2);
    CHECK(std::fabs((m.x1 - m.x0) - 2.0 * rho) <= 2.0);
    // Another object index covers nothing.
    SelectionMaskImage none;
    REQUIRE(trace_selection_mask(*scene, camera_at_z(5.0), w, h, 1, none));
    CHECK(covered(none) == 0);
    CHECK(none.empty());
}

TEST_CASE("selection mask: rows run top-down and columns left-right", "[viewer][outline]") {
    SceneDesc s;
    s.add_object(sphere("upper left", Vec3d(-1.2, 0.8, 0.0), 0.3));
    auto scene = bake(s);
    SelectionMaskImage m;
    REQUIRE(trace_selection_mask(*scene, camera_at_z(5.0), 160, 120, 0, m));
    REQUIRE_FALSE(m.empty());
    CHECK(m.x1 < 80);  // entirely in the left half
    CHECK(m.y1 < 60);  // entirely in the top half (row 0 is the top)
}

TEST_CASE("selection mask: only where the object is seen first", "[viewer][outline]") {
    SceneDesc s;
    s.add_object(sphere("back", Vec3d(0.0, 0.0, -2.0), 1.0));
    s.add_object(sphere("front", Vec3d(0.6, 0.0, 1.0), 0.5));
    auto scene = bake(s);
    const int w = 200, h = 200;
    const CameraDesc cam = camera_at_z(5.0);
    SelectionMaskImage back, front, back_alone;
    REQUIRE(trace_selection_mask(*scene, cam, w, h, 0, back));
    REQUIRE(trace_selection_mask(*scene, cam, w, h, 1, front));
    SceneDesc s2;
    s2.add_object(sphere("back", Vec3d(0.0, 0.0, -2.0), 1.0));
    REQUIRE(trace_selection_mask(*bake(s2), cam, w, h, 0, back_alone));
    size_t overlap = 0, hidden = 0;
    for (size_t i = 0; i < back.pixels.size(); ++i) {
        overlap += back.pixels[i] && front.pixels[i];
        hidden += back_alone.pixels[i] && front.pixels[i];
    }
    CHECK(overlap == 0);  // a pixel shows one object
    CHECK(hidden > 500);  // the front ball hides a good part of the back one...
    CHECK(covered(back) + hidden == covered(back_alone));  // ...and exactly that part is missing
}

TEST_CASE("selection mask: cancelling stops the trace", "[viewer][outline]") {
    SceneDesc s;
    s.add_object(sphere("ball", Vec3d(0.0), 1.0));
    auto scene = bake(s);
    SelectionMaskImage m;
    int rows = 0;
    CHECK_FALSE(trace_selection_mask(*scene, camera_at_z(5.0), 64, 64, 0, m, [&] { return ++rows > 10; }));
    CHECK(rows == 11);
}

TEST_CASE("selection mask worker: traces off the caller's thread and follows the latest request", "[viewer][outline]") {
    SceneDesc s;
    s.add_object(sphere("left", Vec3d(-1.0, 0.0, 0.0), 0.5));
    s.add_object(sphere("right", Vec3d(1.0, 0.0, 0.0), 0.5));
    auto scene = bake(s);
    SelectionMask worker;
    auto wait = [&] {
        auto t0 = std::chrono::steady_clock::now();
        while (worker.busy() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        return !worker.busy();
    };
    worker.request(scene, camera_at_z(5.0), 120, 80, 0);
    REQUIRE(wait());
    auto a = worker.result();
    REQUIRE(a);
    CHECK(a->object == 0);
    CHECK(a->x1 <= 60);
    // The same request again does no work and keeps the result.
    worker.request(scene, camera_at_z(5.0), 120, 80, 0);
    CHECK_FALSE(worker.busy());
    CHECK(worker.result() == a);
    // A new selection: the newest request wins.
    worker.request(scene, camera_at_z(5.0), 120, 80, 1);
    REQUIRE(wait());
    auto b = worker.result();
    REQUIRE(b);
    CHECK(b->object == 1);
    CHECK(b->x0 >= 60);
    CHECK(b->serial > a->serial);
    // Camera moves in quick succession (orbiting): the last view is traced in the end.
    for (int i = 1; i <= 5; ++i) worker.request(scene, camera_at_z(5.0 + i), 120, 80, 1);
    REQUIRE(wait());
    auto c = worker.result();
    REQUIRE(c);
    CHECK(c->camera.position == camera_at_z(10.0).position);
    CHECK(c->object == 1);
    // Nothing selected: no mask, at once.
    worker.request(scene, camera_at_z(5.0), 120, 80, -1);
    CHECK(worker.result() == nullptr);
    CHECK_FALSE(worker.busy());
}

TEST_CASE("selection outline: a ring just outside the mask, soft on its outer side", "[viewer][outline]") {
    // A 3x3 block in a 9x9 image.
    const int w = 9, h = 9;
    std::vector<uint8_t> mask(w * h, 0);
    for (int y = 3; y < 6; ++y)
        for (int x = 3; x < 6; ++x) mask[y * w + x] = 255;
    auto o = outline_of_mask(mask, w, h);
    REQUIRE(o.size() == mask.size());
    int line = 0, soft = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int d = std::max(std::max(3 - x, x - 5), std::max(3 - y, y - 5));  // distance to the block
            const uint8_t v = o[y * w + x];
            if (d <= 0) CHECK(v == 0);  // the object stays uncovered
            else if (d == 1) CHECK(v == 255);
            else if (d == 2) CHECK((v > 0 && v < 255));
            else CHECK(v == 0);
            line += v == 255;
            soft += v > 0 && v < 255;
        }
    CHECK(line == 5 * 5 - 9);
    CHECK(soft == 7 * 7 - 25);
    // Traced masks carry their outline.
    SceneDesc s;
    s.add_object(sphere("ball", Vec3d(0.0), 1.0));
    SelectionMaskImage m;
    REQUIRE(trace_selection_mask(*bake(s), camera_at_z(5.0), 64, 64, 0, m));
    CHECK(m.outline == outline_of_mask(m.pixels, 64, 64));
}
