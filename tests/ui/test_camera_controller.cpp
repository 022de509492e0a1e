// The viewer camera: orbit, pan, zoom, framing and fly mode with collision.
#include <algorithm>
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/editor/manipulate.h"
#include "ui/camera_controller.h"

using namespace ptcr;
using namespace ptcr::ui;

TEST_CASE("Viewer camera starts from a scene camera and gives it back", "[viewer]") {
    CameraDesc c;
    c.position = {1, 2, 3};
    c.target = {0.5, 0.5, -1};
    c.vfov_deg = 50;
    CameraController cc;
    cc.reset(c);
    CameraDesc out = cc.camera();
    CHECK(glm::length(out.position - c.position) < 1e-9);
    CHECK(glm::length(out.target - c.target) < 1e-9);
    CHECK(out.vfov_deg == 50);
}

TEST_CASE("Orbit keeps the target and distance and zoom and pan behave", "[viewer]") {
    CameraDesc c;
    c.position = {0, 1, 4};
    c.target = {0, 0, 0};
    CameraController cc;
    cc.reset(c);
    const double d0 = cc.distance();
    for (int i = 0; i < 20; ++i) cc.orbit(37.0, -11.0);
    CHECK(glm::length(cc.target() - c.target) < 1e-9);
    CHECK(glm::length(cc.eye() - c.target) == Approx(d0));
    // Pitch stays below the pole however far the mouse goes.
    cc.orbit(0.0, -1e6);
    CHECK(std::fabs(glm::dot(cc.forward(), Vec3d(0, 1, 0))) < 0.9999);
    cc.zoom(3.0);
    CHECK(cc.distance() < d0);
    CHECK(glm::length(cc.target() - c.target) < 1e-9);

    // Panning by the full viewport height moves the target by the view height at its depth.
    cc.reset(c);
    const double h = 2.0 * cc.distance() * std::tan(glm::radians(cc.vfov_deg) / 2.0);
    Vec3d t0 = cc.target();
    cc.pan(0.0, 600.0, 600.0);
    CHECK(glm::length(cc.target() - t0) == Approx(h));
    // The point under the cursor follows it: the scene moves down, so the camera moves up.
    CHECK(glm::dot(cc.target() - t0, cc.up()) > 0.0);
}

TEST_CASE("Framing puts a box entirely in view", "[viewer]") {
    CameraController cc;
    CameraDesc c;
    c.position = {3, 3, 3};
    c.target = {0, 0, 0};
    cc.reset(c);
    Vec3d lo(10, 0, -2), hi(12, 1, 0);
    cc.frame(lo, hi);
    ViewBasis v = view_basis(cc.camera(), 1.0);
    Aabb3d b;
    b.grow(lo);
    b.grow(hi);
    for (int i = 0; i < 8; ++i) {
        Vec3d p = project(v, b.corner(i));
        CHECK(p.z > 0.0);
        CHECK(std::fabs(p.x) <= 1.0);
        CHECK(std::fabs(p.y) <= 1.0);
    }
}

TEST_CASE("Fly mode accelerates smoothly and stops at walls", "[viewer]") {
    CameraDesc c;
    c.position = {0, 0, 0};
    c.target = {0, 0, -1};
    CameraController cc;
    cc.reset(c);
    cc.fly_speed = 1.0;
    FlyInput in;
    in.forward = true;
    // Smooth: the first 10 ms step is slower than full speed, and speed then grows.
    cc.fly(in, 0.01);
    const double first = glm::length(cc.eye());
    CHECK(first > 0.0);
    CHECK(first < 0.01);
    for (int i = 0; i < 200; ++i) cc.fly(in, 0.01);
    const double z_free = cc.eye().z;
    CHECK(z_free < -1.5);
    // A wall at z = -3: flying on never passes it.
    auto wall = [](const Vec3d& o, const Vec3d& d, double max_t) -> std::optional<double> {
        if (d.z >= 0.0) return std::nullopt;
        double t = (-3.0 - o.z) / d.z;
        if (t >= 0.0 && t <= max_t) return t;
        return std::nullopt;
    };
    for (int i = 0; i < 1000; ++i) cc.fly(in, 0.01, wall);
    CHECK(cc.eye().z > -3.0);
    CHECK(cc.eye().z < -2.9);
    // Releasing the keys decays the velocity to rest.
    FlyInput none;
    for (int i = 0; i < 300; ++i) cc.fly(none, 0.01, wall);
    CHECK_FALSE(cc.moving());
}

TEST_CASE("Viewer framing fits any box tightly in the view, cm-scale models too", "[viewer]") {
    struct Box {
        Vec3d lo, hi;
    };
    const Box boxes[] = {
        {{-0.01, 0.0, -0.007}, {0.013, 0.062, 0.009}},  // the Avocado: 6 cm tall
        {{-1, -1, -1}, {1, 1, 1}},
        {{-50, 0, -0.5}, {50, 3, 0.5}},      // wide and flat
        {{100, 0, 100}, {100.2, 40, 100.2}},  // a tall pole far from the origin
        {{-2, 0, -30}, {2, 1, 30}},          // deep along the view axis
    };
    for (double aspect : {1.6, 0.75}) {
        for (const Box& b : boxes) {
            const CameraDesc c = CameraController::framing(b.lo, b.hi, 40.0, aspect);
            const ViewBasis v = view_basis(c, aspect);
            double extent = 0.0;
            for (int i = 0; i < 8; ++i) {
                const Vec3d q{(i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z};
                const Vec3d p = project(v, q);
                CHECK(p.z > 0.0);
                CHECK(std::abs(p.x) <= 0.501);  // the middle half of the width
                CHECK(std::abs(p.y) <= 0.751);  // 75% of the height
                extent = std::max({extent, std::abs(p.x) / 0.5, std::abs(p.y) / 0.75});
            }
            CHECK(extent > 0.99);  // tight: the box fills that region, however small it is
            // The orbit camera keeps the same view, and F (frame) gives the same fit again.
            CameraController cc;
            cc.reset(c);
            cc.frame(b.lo, b.hi, aspect);
            CHECK(glm::length(cc.eye() - c.position) <= 1e-6 * glm::length(b.hi - b.lo) + 1e-9);
        }
    }
}
