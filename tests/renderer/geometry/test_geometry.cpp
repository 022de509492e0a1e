// Robust intersection: closed meshes have no cracks, spawned rays never re-hit their own
// surface, at tiny and huge scales and far from the origin.
#include <catch2/catch.hpp>

#include "engine/mesh_shapes.h"
#include "renderer/scene/render_scene.h"
#include "renderer/geometry/triangle.h"
#include "test_util.h"

using namespace ptcr;

namespace {

struct Placement {
    float scale;
    Vec3 offset;
};

// Without rebasing (BakeOptions::rebase), so that world rays test float robustness far from
// the origin as it is; the rebased path is what test_leaks.cpp renders.
std::shared_ptr<const RenderScene> bake_object(ShapeKind kind, const MeshDesc* mesh, const Mat4d& xf) {
    SceneDesc s;
    ObjectDesc o;
    o.shape = kind;
    if (mesh) o.mesh = s.add_mesh(*mesh);
    o.transform = xf;
    s.add_object(o);
    Diagnostics d;
    BakeOptions opt;
    opt.rebase = false;
    return RenderScene::bake(s, opt, d);
}

const Placement kPlacements[] = {
    {1.0f, Vec3(0.0f)}, {1e-4f, Vec3(0.0f)}, {1e4f, Vec3(0.0f)}, {1.0f, Vec3(1e4f, -1e4f, 1e4f)},
    {1e-4f, Vec3(1.0f, 2.0f, 3.0f)},
};

}  // namespace

TEST_CASE("Rays from inside a closed jittered sphere mesh always hit it", "[geometry][watertight]") {
    MeshDesc mesh = make_sphere_mesh(1.0f, 24, 48, 0.15f, 3);
    for (const Placement& pl : kPlacements) {
        Mat4d xf = translation_matrix(Vec3d(pl.offset)) * scale_matrix(Vec3d(pl.scale));
        auto scene = bake_object(ShapeKind::Mesh, &mesh, xf);
        test::Rng rng(11);
        int misses = 0;
        for (int i = 0; i < 20000; ++i) {
            // Anywhere well inside the jittered surface (radius >= 0.85).
            Vec3 local = rng.unit_vector() * (0.8f * std::cbrt(rng.uniform()));
            Ray r{pl.offset + pl.scale * local, rng.unit_vector()};
            if (!scene->intersect(r)) ++misses;
        }
        INFO("scale " << pl.scale << " offset " << pl.offset.x);
        REQUIRE(misses == 0);
    }
}

TEST_CASE("Rays spawned from a hit never re-hit their own surface", "[geometry][watertight]") {
    // Unjittered, the sphere mesh is convex: a ray leaving it outwards hits nothing at all.
    MeshDesc mesh = make_sphere_mesh(1.0f, 16, 32, 0.0f, 5);
    for (const Placement& pl : kPlacements) {
        Mat4d xf = translation_matrix(Vec3d(pl.offset)) * scale_matrix(Vec3d(pl.scale));
        for (ShapeKind kind : {ShapeKind::Mesh, ShapeKind::Sphere}) {
            auto scene = bake_object(kind, kind == ShapeKind::Mesh ? &mesh : nullptr, xf);
            test::Rng rng(13);
            int rehits = 0, escapes_in = 0;
            for (int i = 0; i < 20000; ++i) {
                // From the centre outwards: a radially jittered sphere is star-shaped around it,
                // so the ray crosses the surface exactly once.
                Vec3 dir = rng.unit_vector();
                auto hit = scene->intersect({pl.offset, dir});
                REQUIRE(hit.has_value());
                // Continue outwards: nothing more to hit.
                if (scene->intersect(spawn_ray(hit->sp, dir))) ++rehits;
                // Any direction on the outer side of the surface must escape too (for the
                // analytic sphere, which is convex); inward directions must hit the far side.
                Vec3 w = rng.unit_vector();
                Ray r = spawn_ray(hit->sp, w);
                auto h2 = scene->intersect(r);
                bool outward = glm::dot(w, hit->sp.ng) > 0;
                if (kind == ShapeKind::Sphere) {
                    if (outward && h2) ++rehits;
                    if (!outward && !h2) ++escapes_in;
                    // The far-side hit must be a real chord, not the starting point.
                    if (!outward && h2) CHECK(h2->t * glm::length(w) > 1e-3f * pl.scale * std::fabs(glm::dot(w, hit->sp.ng)));
                }
            }
            INFO("kind " << int(kind) << " scale " << pl.scale << " offset " << pl.offset.x);
            REQUIRE(rehits == 0);
            REQUIRE(escapes_in == 0);
        }
    }
}

TEST_CASE("Rays leaving a jittered closed mesh never re-hit the triangle they leave", "[geometry][watertight]") {
    MeshDesc mesh = make_sphere_mesh(1.0f, 16, 32, 0.15f, 5);
    for (const Placement& pl : kPlacements) {
        Mat4d xf = translation_matrix(Vec3d(pl.offset)) * scale_matrix(Vec3d(pl.scale));
        auto scene = bake_object(ShapeKind::Mesh, &mesh, xf);
        test::Rng rng(19);
        int same = 0;
        for (int i = 0; i < 20000; ++i) {
            auto hit = scene->intersect({pl.offset, rng.unit_vector()});
            REQUIRE(hit.has_value());
            for (int k = 0; k < 2; ++k) {  // leave on both sides
                auto h2 = scene->intersect(spawn_ray(hit->sp, rng.unit_vector()));
                if (h2 && h2->prim == hit->prim) ++same;
            }
        }
        INFO("scale " << pl.scale << " offset " << pl.offset.x);
        REQUIRE(same == 0);
    }
}

TEST_CASE("Spawned rays do not re-intersect the triangle they leave", "[geometry][watertight]") {
    test::Rng rng(17);
    for (const Placement& pl : kPlacements) {
        for (int i = 0; i < 20000; ++i) {
            Vec3 p0 = pl.offset + pl.scale * rng.in_box(-1, 1);
            Vec3 p1 = pl.offset + pl.scale * rng.in_box(-1, 1);
            Vec3 p2 = pl.offset + pl.scale * rng.in_box(-1, 1);
            Vec3 c = glm::cross(p1 - p0, p2 - p0);
            if (!(glm::length(c) > 1e-6f * pl.scale * pl.scale)) continue;
            // A ray hitting the triangle from a random point.
            Vec3 target = (p0 + p1 + p2) / 3.0f + 0.2f * ((p1 - p0) * rng.uniform(-1, 1) + (p2 - p0) * rng.uniform(-1, 1));
            Vec3 o = pl.offset + pl.scale * 3.0f * rng.in_box(-1, 1);
            Ray r{o, target - o};
            auto h = intersect_triangle(r, kInfinity, p0, p1, p2);
            if (!h) continue;
            SurfacePoint sp = triangle_point(*h, p0, p1, p2);
            Ray out = spawn_ray(sp, rng.unit_vector());
            INFO("scale " << pl.scale << " offset " << pl.offset.x);
            REQUIRE_FALSE(intersect_triangle(out, kInfinity, p0, p1, p2).has_value());
        }
    }
}

TEST_CASE("Rays leaving one triangle of a flat quad never hit its coplanar neighbour", "[geometry][watertight]") {
    for (const Placement& pl : kPlacements) {
        auto scene = bake_object(ShapeKind::Quad, nullptr,
                                 translation_matrix(Vec3d(pl.offset)) * scale_matrix(Vec3d(pl.scale)));
        test::Rng rng(29);
        int hits = 0;
        for (int i = 0; i < 20000; ++i) {
            // Aim at points near the shared diagonal from above and below, leave in any direction.
            float a = rng.uniform(-1, 1);
            Vec3 target = pl.offset + pl.scale * Vec3(a + rng.uniform(-1e-3f, 1e-3f), 0.0f, a);
            Vec3 o = target + pl.scale * Vec3(rng.uniform(-1, 1), rng.uniform() < 0.5f ? 1.0f : -1.0f, rng.uniform(-1, 1));
            auto h = scene->intersect({o, target - o});
            if (!h) continue;
            if (scene->intersect(spawn_ray(h->sp, rng.unit_vector()))) ++hits;
        }
        INFO("scale " << pl.scale << " offset " << pl.offset.x);
        REQUIRE(hits == 0);
    }
}

TEST_CASE("Far geometry is visible: no maximum ray distance", "[geometry]") {
    for (float dist : {1e5f, 1e7f, 1e9f}) {
        auto scene = bake_object(ShapeKind::Sphere, nullptr,
                                 compose_trs({0, 0, -double(dist)}, {0, 0, 0}, Vec3d(double(dist) * 0.01)));
        auto h = scene->intersect({Vec3(0.0f), Vec3(0, 0, -1)});
        REQUIRE(h.has_value());
        CHECK(h->t == Approx(dist * 0.99f).epsilon(1e-5));
    }
}

TEST_CASE("Degenerate triangles never hit and never produce NaN", "[geometry]") {
    Vec3 a(0, 0, 0), b(1, 1, 1);
    Ray r{Vec3(0.5f, 0.5f, -1), Vec3(0, 0, 1)};
    REQUIRE_FALSE(intersect_triangle(r, kInfinity, a, a, a).has_value());
    REQUIRE_FALSE(intersect_triangle(r, kInfinity, a, b, 2.0f * b).has_value());  // collinear
    Ray zero{Vec3(0), Vec3(0)};
    REQUIRE_FALSE(intersect_triangle(zero, kInfinity, Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)).has_value());
}

TEST_CASE("Transforms: non-uniform scale, rotation and mirroring of spheres and meshes", "[geometry]") {
    // An ellipsoid with semi-axes (2, 0.5, 1), rotated 90 degrees about z: the x semi-axis
    // becomes y.
    Mat4d xf = compose_trs({1, 2, 3}, {0, 0, 90}, {2, 0.5, 1});
    auto scene = bake_object(ShapeKind::Sphere, nullptr, xf);
    auto hy = scene->intersect({Vec3(1, 10, 3), Vec3(0, -1, 0)});
    REQUIRE(hy);
    CHECK(hy->sp.p.y == Approx(4.0f).epsilon(1e-5));
    CHECK(hy->sp.ng.y == Approx(1.0f).epsilon(1e-5));
    auto hx = scene->intersect({Vec3(10, 2, 3), Vec3(-1, 0, 0)});
    REQUIRE(hx);
    CHECK(hx->sp.p.x == Approx(1.5f).epsilon(1e-5));
    // Normals by the inverse transpose: on a stretched sphere the normal is not the position.
    auto hd = scene->intersect({Vec3(1.3f, 10, 3), Vec3(0, -1, 0)});
    REQUIRE(hd);
    Vec3 q = hd->sp.p - Vec3(1, 2, 3);  // ellipsoid (x/0.5)^2 + (y/2)^2 + z^2 = 1 after rotation
    Vec3 grad = glm::normalize(Vec3(q.x / 0.25f, q.y / 4.0f, q.z));
    CHECK(glm::dot(grad, hd->sp.ng) == Approx(1.0f).epsilon(1e-5));

    // A mirrored quad keeps its authored facing (normal +y stays +y under a flip in x).
    auto quad = bake_object(ShapeKind::Quad, nullptr, scale_matrix({-1, 1, 1}));
    auto hq = quad->intersect({Vec3(0.2f, 1, 0.1f), Vec3(0, -1, 0)});
    REQUIRE(hq);
    CHECK(hq->sp.ng.y > 0.99f);
    // The box convenience shape under non-uniform scale.
    auto box = bake_object(ShapeKind::Box, nullptr, compose_trs({0, 0, 0}, {0, 45, 0}, {1, 2, 3}));
    auto hb = box->intersect({Vec3(0, 10, 0), Vec3(0, -1, 0)});
    REQUIRE(hb);
    CHECK(hb->sp.p.y == Approx(2.0f));
}
