// Tests for the editor's geometry (engine/editor/manipulate.h): the projection matches the
// renderer's camera, view-plane drags keep the pivot under the mouse at its depth, framing shows
// every corner, world bounds are exact, and new primitives land in view.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "engine/editor/manipulate.h"
#include "engine/editor/trs.h"
#include "renderer/integrator/camera.h"

using namespace ptcr;

namespace {

std::vector<CameraDesc> test_cameras() {
    std::vector<CameraDesc> cams;
    CameraDesc a;
    cams.push_back(a);
    CameraDesc b;
    b.position = {3, 2, -4};
    b.target = {-1, 0.5, 1};
    b.vfov_deg = 70.0;
    cams.push_back(b);
    CameraDesc c;  // looking straight down: the up vector is parallel to the view direction
    c.position = {0, 10, 0};
    c.target = {0, 0, 0};
    c.vfov_deg = 20.0;
    cams.push_back(c);
    CameraDesc d = b;
    d.orthographic = true;
    d.ortho_height = 3.0;
    cams.push_back(d);
    return cams;
}

}  // namespace

TEST_CASE("editor: the projection inverts the renderer's primary rays", "[editor]") {
    for (const CameraDesc& desc : test_cameras()) {
        if (desc.orthographic) continue;  // renderer/integrator/camera.cpp is perspective only
        const int w = 160, h = 90;
        Camera cam(desc, w, h);
        ViewBasis v = view_basis(desc, double(w) / h);
        for (float fy : {0.0f, 20.5f, 45.0f, 89.0f})
            for (float fx : {0.0f, 33.3f, 80.0f, 159.0f}) {
                Ray r = cam.generate_ray(fx, fy, Vec2(0.5f));
                Vec3d p = Vec3d(r.o) + 3.0 * Vec3d(r.d);
                Vec3d ndc = project(v, p);
                CHECK(ndc.x == Approx(2.0 * double(fx) / w - 1.0).margin(1e-4));
                CHECK(ndc.y == Approx(1.0 - 2.0 * double(fy) / h).margin(1e-4));
                CHECK(ndc.z > 0.0);
            }
    }
}

TEST_CASE("editor: a view-plane drag keeps the pivot under the mouse at its depth", "[editor]") {
    const double aspect = 1.6;
    for (const CameraDesc& cam : test_cameras()) {
        ViewBasis v = view_basis(cam, aspect);
        const Mat4d m = compose_trs({0.3, -0.2, 0.1}, {15, 40, -5}, {1, 2, 0.5});
        const Vec3d pivot = cam.target + Vec3d(0.2, 0.1, -0.3);
        const Vec3d p0 = project(v, pivot);
        REQUIRE(p0.z > 0.0);
        for (Vec2 to : {Vec2(0.5f, -0.25f), Vec2(-0.9f, 0.9f), Vec2(0.0f, 0.0f)}) {
            Mat4d moved = drag_in_view_plane(m, cam, aspect, Vec2(p0), to, pivot);
            // The pivot is a point of the object: where does the moved object put it?
            Vec3d pivot_after = transform_point(moved, transform_point(glm::inverse(m), pivot));
            Vec3d p1 = project(v, pivot_after);
            CHECK(p1.x == Approx(to.x).margin(1e-6));
            CHECK(p1.y == Approx(to.y).margin(1e-6));
            CHECK(p1.z == Approx(p0.z).epsilon(1e-9));
            // Only a translation was added: the linear part is untouched.
            for (int c = 0; c < 3; ++c) CHECK(glm::length(Vec3d(moved[c] - m[c])) < 1e-12);
        }
        // Grabbing off-centre moves the pivot by the mouse's NDC offset.
        Vec2 from(Vec2(p0) + Vec2(0.1f, 0.05f)), to(Vec2(p0) + Vec2(-0.2f, 0.3f));
        Mat4d moved = drag_in_view_plane(m, cam, aspect, from, to, pivot);
        Vec3d p1 = project(v, transform_point(moved, transform_point(glm::inverse(m), pivot)));
        CHECK(p1.x - p0.x == Approx(double(to.x - from.x)).margin(1e-6));
        CHECK(p1.y - p0.y == Approx(double(to.y - from.y)).margin(1e-6));
    }
    // A pivot behind the camera cannot be dragged.
    CameraDesc cam;
    Mat4d m(1.0);
    CHECK(drag_in_view_plane(m, cam, 1.0, Vec2(0), Vec2(0.5f), Vec3d(0, 0, 10)) == m);
}

TEST_CASE("editor: framing keeps the view direction and shows all 8 corners", "[editor]") {
    std::vector<Aabb3d> boxes;
    Aabb3d a;
    a.grow({-1, -1, -1});
    a.grow({1, 1, 1});
    boxes.push_back(a);
    Aabb3d b;
    b.grow({10, 0, -3});
    b.grow({30, 0.5, 40});  // long and flat, far from the camera
    boxes.push_back(b);
    Aabb3d c;
    c.grow({2, 2, 2});  // a single point
    boxes.push_back(c);
    for (const CameraDesc& cam : test_cameras())
        for (double aspect : {0.5, 1.0, 2.4})
            for (const Aabb3d& box : boxes) {
                CameraDesc f = frame_bounds(cam, box, aspect);
                Vec3d d0 = glm::normalize(cam.target - cam.position);
                Vec3d d1 = glm::normalize(f.target - f.position);
                CHECK(glm::length(d1 - d0) < 1e-9);
                ViewBasis v = view_basis(f, aspect);
                double extent = 0.0;
                for (int i = 0; i < 8; ++i) {
                    Vec3d p = project(v, box.corner(i));
                    CHECK(p.z > 0.0);
                    CHECK(std::fabs(p.x) <= 1.0);
                    CHECK(std::fabs(p.y) <= 1.0);
                    extent = std::max({extent, std::fabs(p.x), std::fabs(p.y)});
                }
                // Not absurdly far away: the box fills a fair part of the view.
                if (glm::length(box.extent()) > 0.0) CHECK(extent > 0.25);
            }
    CameraDesc cam;
    CHECK(frame_bounds(cam, Aabb3d{}, 1.0).position == cam.position);  // empty: unchanged
}

TEST_CASE("editor: world bounds are exact for every shape", "[editor]") {
    SceneDesc s;
    MeshDesc mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
    mesh.indices = {0, 1, 2, 0, 2, 3};
    s.add_mesh(mesh);
    const Mat4d m = compose_trs({1, -2, 0.5}, {30, -45, 60}, {0.5, 2, 1.5});
    for (ShapeKind shape : {ShapeKind::Mesh, ShapeKind::Sphere, ShapeKind::Quad, ShapeKind::Box}) {
        ObjectDesc o;
        o.shape = shape;
        o.mesh = 0;
        o.transform = m;
        s.objects.push_back(o);
    }
    // Dense points on each shape in object space; their transformed bounds must match.
    auto object_points = [&](ShapeKind shape) {
        std::vector<Vec3d> pts;
        if (shape == ShapeKind::Mesh) {
            for (const Vec3& p : mesh.positions) pts.push_back(Vec3d(p));
            return pts;
        }
        const int n = 200;
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
                double u = double(i) / n, w = double(j) / n;
                if (shape == ShapeKind::Sphere) {
                    double th = u * M_PI, ph = w * 2.0 * M_PI;
                    pts.push_back({std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)});
                } else if (shape == ShapeKind::Quad) {
                    pts.push_back({2 * u - 1, 0, 2 * w - 1});
                } else {
                    for (int k = 0; k < 8; ++k) pts.push_back({k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1});
                }
            }
        return pts;
    };
    for (int i = 0; i < 4; ++i) {
        INFO("shape " << i);
        Aabb3d b = object_world_bounds(s, i);
        REQUIRE_FALSE(b.empty());
        Aabb3d sampled;
        for (const Vec3d& p : object_points(s.objects[static_cast<size_t>(i)].shape))
            sampled.grow(transform_point(m, p));
        for (int a = 0; a < 3; ++a) {
            CHECK(sampled.lo[a] >= b.lo[a] - 1e-9);
            CHECK(sampled.hi[a] <= b.hi[a] + 1e-9);
            CHECK(sampled.lo[a] == Approx(b.lo[a]).margin(2e-3));
            CHECK(sampled.hi[a] == Approx(b.hi[a]).margin(2e-3));
        }
    }
    CHECK(object_world_bounds(s, 7).empty());
    s.objects[0].mesh = 5;  // a bad mesh index gives empty bounds, not a crash
    CHECK(object_world_bounds(s, 0).empty());
    s.objects[1].visible = false;
    Aabb3d all = scene_world_bounds(s);
    CHECK_FALSE(all.empty());
}

TEST_CASE("editor: new primitives are placed in view in front of the camera", "[editor]") {
    for (const CameraDesc& cam : test_cameras()) {
        const double aspect = 1.5;
        ViewBasis v = view_basis(cam, aspect);
        SceneDesc s;
        s.objects.push_back(make_sphere_object(cam, aspect));
        s.objects.push_back(make_box_object(cam, aspect));
        s.objects.push_back(make_quad_object(cam, aspect));
        CHECK(s.objects[0].shape == ShapeKind::Sphere);
        CHECK(s.objects[1].shape == ShapeKind::Box);
        CHECK(s.objects[2].shape == ShapeKind::Quad);
        for (int i = 0; i < 3; ++i) {
            Aabb3d b = object_world_bounds(s, i);
            Vec3d c = project(v, b.center());
            CHECK(std::fabs(c.x) < 1e-6);
            CHECK(std::fabs(c.y) < 1e-6);
            CHECK(c.z == Approx(glm::length(cam.target - cam.position)));
            for (int k = 0; k < 8; ++k) {
                Vec3d p = project(v, b.corner(k));
                CHECK(p.z > 0.0);
                CHECK(std::fabs(p.x) < 1.0);
                CHECK(std::fabs(p.y) < 1.0);
            }
        }
        // The quad faces the camera: its +Y normal points back at the viewer.
        Vec3d n = glm::normalize(transform_vector(s.objects[2].transform, {0, 1, 0}));
        CHECK(glm::dot(n, v.forward) == Approx(-1.0));
    }
}

TEST_CASE("editor: TRS decomposition inverts compose_trs", "[editor]") {
    auto close = [](const Mat4d& a, const Mat4d& b) {
        double e = 0.0;
        for (int c = 0; c < 4; ++c) e = std::max(e, glm::length(a[c] - b[c]));
        return e < 1e-9;
    };
    const Vec3d rots[] = {{0, 0, 0}, {10, 20, 30}, {-170, 85, 179}, {45, -89.9, -120}, {0, 90, 0}, {30, -90, 10}};
    const Vec3d scales[] = {{1, 1, 1}, {0.5, 2, 3}, {-1, 1, 1}, {1e-3, 1e3, 1}};
    for (const Vec3d& r : rots)
        for (const Vec3d& sc : scales) {
            INFO("rotation " << r.x << " " << r.y << " " << r.z << " scale " << sc.x << " " << sc.y << " " << sc.z);
            Mat4d m = compose_trs({1, -2, 3}, r, sc);
            Trs t;
            CHECK(decompose_trs(m, &t));
            CHECK(close(compose_trs(t), m));
            CHECK(t.translation == Vec3d(1, -2, 3));
            CHECK(std::fabs(t.rotation_deg.y) <= 90.0 + 1e-9);
            // Euler angles come back as given when unambiguous (|y| < 90, positive scale).
            if (std::fabs(r.y) < 89.0 && sc.x > 0) {
                CHECK(t.rotation_deg.x == Approx(r.x).margin(1e-7));
                CHECK(t.rotation_deg.y == Approx(r.y).margin(1e-7));
                CHECK(t.rotation_deg.z == Approx(r.z).margin(1e-7));
                CHECK(t.scale.x == Approx(sc.x));
            }
        }
    Mat4d shear(1.0);
    shear[1][0] = 0.5;  // x += 0.5 y
    Trs t;
    CHECK_FALSE(decompose_trs(shear, &t));
    CHECK(is_finite(t.rotation_deg));
    CHECK_FALSE(decompose_trs(scale_matrix({1, 0, 1}), &t));  // a flattened object
}

TEST_CASE("editor: look_transform points -Z along the direction", "[editor]") {
    for (Vec3d dir : {Vec3d(1, 0, 0), Vec3d(0, -1, 0), Vec3d(0, 1, 0), Vec3d(0.3, -2, 0.7), Vec3d(0, 0, 0)}) {
        Mat4d m = look_transform({1, 2, 3}, dir);
        Vec3d want = glm::length(dir) > 0 ? glm::normalize(dir) : Vec3d(0, -1, 0);
        CHECK(glm::length(forward_axis(m) - want) < 1e-12);
        CHECK(glm::length(transform_point(m, {0, 0, 0}) - Vec3d(1, 2, 3)) < 1e-12);
        Trs t;
        CHECK(decompose_trs(m, &t));  // a pure rotation and translation
        CHECK(glm::length(t.scale - Vec3d(1.0)) < 1e-12);
    }
}
