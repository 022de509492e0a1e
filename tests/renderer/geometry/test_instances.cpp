// The two-level render scene: instances of shared mesh geometry under arbitrary transforms
// trace exactly what flattened world-space triangles would, stay watertight and free of
// self-intersection, and a re-bake after moving an object reuses every mesh BVH.
#include <catch2/catch.hpp>

#include <cmath>
#include <utility>

#include "engine/mesh_shapes.h"
#include "renderer/geometry/ray.h"
#include "renderer/scene/render_scene.h"
#include "renderer/geometry/triangle.h"
#include "render_util.h"
#include "test_util.h"

using namespace ptcr;

namespace {

using test::jagged_mesh;

// Transforms with rotation, non-uniform scale, mirroring and translation.
Mat4d random_transform(test::Rng& rng, int i) {
    Vec3d scale(rng.uniform(0.2f, 3.0f), rng.uniform(0.2f, 3.0f), rng.uniform(0.2f, 3.0f));
    if (i % 3 == 1) scale.x = -scale.x;  // a mirror
    if (i % 5 == 0) scale = Vec3d(1.0);
    return compose_trs(Vec3d(rng.in_box(-4, 4)), Vec3d(rng.in_box(-180, 180)), scale);
}

SceneDesc instanced_scene(test::Rng& rng, int objects) {
    SceneDesc s;
    const MeshId a = s.add_mesh(jagged_mesh(rng, 300));
    const MeshId b = s.add_mesh(make_sphere_mesh(1.0f, 12, 24, 0.1f, 7));
    for (int i = 0; i < objects; ++i) {
        ObjectDesc o;
        o.name = "o" + std::to_string(i);
        o.mesh = i % 2 ? a : b;  // each mesh shared by several objects
        o.transform = random_transform(rng, i);
        s.add_object(o);
    }
    ObjectDesc q;  // flat geometry and a sphere share the top level with the instances
    q.shape = ShapeKind::Quad;
    q.transform = compose_trs(Vec3d(0, -5, 0), Vec3d(0), Vec3d(20));
    s.add_object(q);
    ObjectDesc sp;
    sp.shape = ShapeKind::Sphere;
    sp.transform = compose_trs(Vec3d(2, 5, 1), Vec3d(0), Vec3d(1.5));
    s.add_object(sp);
    return s;
}

// Instances unless `flatten` (the flat geometry's triangle budget) is given.
std::shared_ptr<const RenderScene> bake(const SceneDesc& s, bool use_bvh = true, bool scalar = false,
                                        const RenderScene* reuse = nullptr, size_t flatten = 0) {
    Diagnostics diag;
    BakeOptions opt;
    opt.use_bvh = use_bvh;
    opt.scalar_traversal = scalar;
    opt.flatten_triangles = flatten;
    return RenderScene::bake(s, opt, diag, reuse);
}

}  // namespace

TEST_CASE("Instances: hits equal flattened world-space triangles", "[instances][bvh]") {
    test::Rng rng(5);
    SceneDesc s = instanced_scene(rng, 12);
    auto sc = bake(s);
    REQUIRE(sc->bvh_summary().geometries == 3);  // two meshes and the static quad
    REQUIRE(sc->instances().size() == 13);
    // Independent flattening: positions through the double transform, no render scene.
    std::vector<std::pair<TriangleVerts, int>> world;
    for (size_t oi = 0; oi < s.objects.size(); ++oi) {
        const ObjectDesc& o = s.objects[oi];
        if (o.shape != ShapeKind::Mesh) continue;
        const MeshDesc& m = s.meshes[static_cast<size_t>(o.mesh)];
        for (size_t t = 0; t < m.indices.size(); t += 3) {
            TriangleVerts tv;
            Vec3* v = &tv.p0;
            for (int k = 0; k < 3; ++k) v[k] = Vec3(transform_point(o.transform, Vec3d(m.positions[m.indices[t + size_t(k)]])));
            world.emplace_back(tv, int(oi));
        }
    }
    auto simd = sc;
    auto scal = bake(s, true, true);
    auto brute = bake(s, false);
    test::Rng rr(6);
    int hits = 0, compared = 0;
    for (int i = 0; i < 3000; ++i) {
        Ray r{rr.in_box(-9, 9), rr.unit_vector()};
        auto h = simd->intersect(r);
        auto hs = scal->intersect(r);
        auto hb = brute->intersect(r);
        INFO("ray " << i);
        REQUIRE(h.has_value() == hs.has_value());
        REQUIRE(h.has_value() == hb.has_value());
        REQUIRE(simd->occluded(r, kInfinity) == h.has_value());
        REQUIRE(scal->occluded(r, kInfinity) == h.has_value());
        if (!h) continue;
        ++hits;
        REQUIRE(h->prim == hs->prim);
        REQUIRE(h->t == hs->t);
        CHECK(hb->t == Approx(h->t).epsilon(1e-5));
        // Against the independently flattened meshes: the same object at the same distance.
        float best = kInfinity;
        int obj = -1;
        for (const auto& [tv, o] : world) {
            auto th = intersect_triangle(r, best, tv.p0, tv.p1, tv.p2);
            if (th && th->t < best) best = th->t, obj = o;
        }
        if (h->info.object >= 0 && s.objects[size_t(h->info.object)].shape == ShapeKind::Mesh) {
            ++compared;
            REQUIRE(obj == h->info.object);
            CHECK(h->t == Approx(best).epsilon(1e-4));
            // The hit point is on the world triangle within its error bound, widened for the
            // float transform.
            Vec3 p = r.o + h->t * r.d;
            CHECK(glm::length(p - h->sp.p) <= 1e-4f * (1.0f + glm::length(p)));
        } else {
            CHECK((obj < 0 || best >= h->t * (1.0f - 1e-4f)));
        }
        // Shading data is in world space and unit length.
        CHECK(glm::length(h->sp.ng) == Approx(1.0f).margin(1e-4));
        CHECK(glm::length(h->ns) == Approx(1.0f).margin(1e-4));
    }
    CHECK(hits > 1000);
    CHECK(compared > 250);
}

TEST_CASE("Instances: closed meshes stay watertight and never self-intersect under transforms",
          "[instances][watertight]") {
    // A closed sphere mesh placed far from the origin, tiny, huge, mirrored and sheared: rays
    // from inside must leave through the surface, and a ray spawned back inward must hit the
    // mesh again on the far side, never the triangle it left.
    const Mat4d shear = [] {
        Mat4d m(1.0);
        m[1][0] = 0.7;  // x += 0.7 y
        return m;
    }();
    const std::vector<Mat4d> transforms = {
        compose_trs(Vec3d(1e4, -2e4, 3e3), Vec3d(10, 20, 30), Vec3d(50.0)),
        compose_trs(Vec3d(1e-3, 2e-3, 0), Vec3d(45, 0, 10), Vec3d(1e-3)),
        compose_trs(Vec3d(-300, 7, 2), Vec3d(0, 90, 0), Vec3d(-2.0, 0.5, 8.0)),
        compose_trs(Vec3d(3, 1, -2), Vec3d(12, 34, 56), Vec3d(1.0)) * shear,
    };
    for (size_t ti = 0; ti < transforms.size(); ++ti) {
        SceneDesc s;
        ObjectDesc ball;
        ball.mesh = s.add_mesh(make_sphere_mesh(1.0f, 24, 48));  // convex: outward rays escape
        ball.transform = transforms[ti];
        s.add_object(ball);
        for (int variant = 0; variant < 3; ++variant) {
            // SIMD and scalar traversal of the instance, and the mesh copied into world space.
            const bool scalar = variant == 1;
            auto sc = bake(s, true, scalar, nullptr, variant == 2 ? SceneGeometry::kDefaultFlattenTriangles : 0);
            REQUIRE(sc->instances()[0].geom->source == (variant == 2 ? nullptr : s.meshes.shared(0)));
            test::Rng rng(11 + ti);
            int misses = 0, rehits = 0;
            for (int i = 0; i < 5000; ++i) {
                Vec3 local = rng.unit_vector() * (0.7f * std::cbrt(rng.uniform()));
                Ray r{sc->to_render(transform_point(transforms[ti], Vec3d(local))), rng.unit_vector()};  // render space
                auto h = sc->intersect(r);
                if (!h) { ++misses; continue; }
                auto h2 = sc->intersect(spawn_ray(h->sp, -r.d));
                if (!h2 || h2->prim == h->prim) ++rehits;
                // Leaving outward escapes: nothing else is there.
                if (sc->intersect(spawn_ray(h->sp, r.d))) ++rehits;
            }
            INFO("transform " << ti << " variant " << variant);
            CHECK(misses == 0);
            CHECK(rehits == 0);
        }
    }
}

TEST_CASE("Re-baking after a move reuses every mesh BVH and gives a fresh bake's hits",
          "[instances][reuse]") {
    test::Rng rng(9);
    SceneDesc s = instanced_scene(rng, 8);
    auto first = bake(s);
    REQUIRE(first->geometries_built() == 2);

    SceneDesc moved = s;  // what the viewer sends: a copy sharing the meshes
    moved.objects[3].transform = compose_trs(Vec3d(0.5, 1, -1), Vec3d(30, 0, 0), Vec3d(0.8));
    auto again = bake(moved, true, false, first.get());
    CHECK(again->geometries_built() == 0);
    CHECK(again->geometries_reused() == 2);
    CHECK(again->instances()[0].geom == first->instances()[0].geom);  // the static quad too
    for (size_t i = 0; i < again->instances().size(); ++i)
        CHECK(again->instances()[i].geom == first->instances()[i].geom);
    CHECK(test::require_same_hits(*again, *bake(moved), 10, test::SameHit::Exact) > 500);

    // Changing a quad rebuilds only the flat geometry.
    SceneDesc quad_moved = moved;
    quad_moved.objects[8].transform = compose_trs(Vec3d(0, -6, 0), Vec3d(0), Vec3d(20));
    auto q = bake(quad_moved, true, false, again.get());
    CHECK(q->geometries_built() == 0);
    CHECK(q->instances()[0].geom != again->instances()[0].geom);

    // Writing to a mesh clones it (CowList): the edited mesh is rebuilt, the other reused,
    // and the earlier scene keeps its geometry.
    SceneDesc edited = moved;
    edited.meshes.edit(0).positions[0] += Vec3(0.5f);
    CHECK(&edited.meshes[0] != &moved.meshes[0]);
    CHECK(&edited.meshes[1] == &moved.meshes[1]);
    auto e = bake(edited, true, false, again.get());
    CHECK(e->geometries_built() == 1);
    CHECK(e->geometries_reused() == 1);
    // The earlier bake still holds the mesh it was built from, unchanged.
    for (const Instance& in : again->instances())
        if (in.geom->source) CHECK((in.geom->source == moved.meshes.shared(0) || in.geom->source == moved.meshes.shared(1)));
}

TEST_CASE("Emissive instances: light triangles are in world space", "[instances][lights]") {
    SceneDesc s;
    MaterialId glow = s.add_material(diffuse_material("glow", Vec3(0.5f), Vec3(4.0f)));
    ObjectDesc o;
    o.mesh = s.add_mesh(make_sphere_mesh(1.0f, 6, 12));
    o.material = glow;
    o.transform = compose_trs(Vec3d(10, 0, 0), Vec3d(0, 45, 0), Vec3d(2.0, 1.0, 0.5));
    s.add_object(o);
    auto sc = bake(s);
    REQUIRE(!sc->lights().empty());
    double area = 0.0;
    for (const Light& l : sc->lights()) {
        if (l.kind != LightKind::Triangle) continue;
        const TriangleVerts& e = sc->emitter_triangle(l.index);
        TriangleVerts w = sc->triangle(l.prim);
        CHECK(glm::length(e.p0 - w.p0) < 1e-5f);
        CHECK(glm::length(e.p2 - w.p2) < 1e-5f);
        CHECK(sc->to_world(e.p0).x > 7.0);  // placed by the transform (render space: rebased)
        area += l.area;
        // A ray at the light's centroid hits that light.
        Vec3 c = (e.p0 + e.p1 + e.p2) / 3.0f;
        Vec3 n = glm::normalize(glm::cross(e.p1 - e.p0, e.p2 - e.p0));
        auto h = sc->intersect(Ray{c + 0.01f * n, -n});
        REQUIRE(h);
        CHECK(h->info.light >= 0);
    }
    // The lights' area is the transformed mesh's, computed here from the description: a
    // dropped or misapplied scale (the unscaled mesh has ~12, this ellipsoid ~15) fails.
    const MeshDesc& mesh = s.meshes[0];
    double expected = 0.0, unscaled = 0.0;
    for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        Vec3d p[3], q[3];
        for (int k = 0; k < 3; ++k) {
            q[k] = Vec3d(mesh.positions[mesh.indices[i + size_t(k)]]);
            p[k] = transform_point(o.transform, q[k]);
        }
        expected += 0.5 * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
        unscaled += 0.5 * glm::length(glm::cross(q[1] - q[0], q[2] - q[0]));
    }
    INFO("light area " << area << ", transformed mesh " << expected << ", unscaled " << unscaled);
    CHECK(area == Approx(expected).epsilon(1e-4));
    CHECK(std::fabs(expected - unscaled) > 0.1 * unscaled);  // the scale matters here
}

TEST_CASE("Refit: moved vertices keep exact hits on both node widths", "[instances][refit][bvh]") {
    test::Rng rng(31);
    MeshDesc m = jagged_mesh(rng, 2000);
    std::vector<TriangleVerts> tris(m.indices.size() / 3);
    auto fill = [&] {
        for (size_t t = 0; t < tris.size(); ++t)
            tris[t] = {m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]], m.positions[m.indices[3 * t + 2]]};
    };
    fill();
    std::vector<Aabb> boxes;
    for (const TriangleVerts& t : tris) {
        Aabb b;
        b.grow(t.p0); b.grow(t.p1); b.grow(t.p2);
        boxes.push_back(b);
    }
    Bvh bin;
    bin.build(boxes);
    for (WideWidth width : {WideWidth::Four, WideWidth::Eight}) {
        WideBvh w;
        w.build(bin, &tris[0].p0, uint32_t(tris.size()), width);
        // Deform: a twist and a swell, far beyond the original boxes.
        MeshDesc moved = m;
        for (Vec3& p : moved.positions) {
            const float a = 1.5f * p.y;
            p = Vec3(std::cos(a) * p.x - std::sin(a) * p.z, 1.3f * p.y, std::sin(a) * p.x + std::cos(a) * p.z) +
                0.2f * rng.in_box(-1, 1);
        }
        std::swap(m, moved);
        fill();
        w.refit(&tris[0].p0);
        test::Rng rr(32);
        int hits = 0;
        for (int i = 0; i < 3000; ++i) {
            Ray r{rr.in_box(-3, 3), rr.unit_vector()};
            float best = kInfinity;
            uint32_t prim = kNoPrim;
            for (uint32_t p = 0; p < tris.size(); ++p) {
                auto h = intersect_triangle(r, best, tris[p].p0, tris[p].p1, tris[p].p2);
                if (h && h->t < best) best = h->t, prim = p;
            }
            for (bool scalar : {false, true}) {
                WideHit wh;
                const bool hit = w.intersect(r, kInfinity, &wh, {}, scalar);
                INFO("ray " << i << " width " << w.width() << " scalar " << scalar);
                REQUIRE(hit == (prim != kNoPrim));
                REQUIRE(w.occluded(r, kInfinity, {}, scalar) == hit);
                if (!hit) continue;
                REQUIRE(wh.t == best);
            }
            hits += prim != kNoPrim;
        }
        CHECK(hits > 400);
        std::swap(m, moved);  // back to the original for the next width
        fill();
    }
}

TEST_CASE("Re-baking after moving a mesh's vertices refits its BVH", "[instances][refit][reuse]") {
    test::Rng rng(41);
    SceneDesc s;
    ObjectDesc o;
    o.mesh = s.add_mesh(make_sphere_mesh(1.0f, 24, 48));
    o.transform = compose_trs(Vec3d(1, 2, 3), Vec3d(10, 20, 30), Vec3d(1.5));
    s.add_object(o);
    auto first = bake(s);
    SceneDesc edited = s;
    for (Vec3& p : edited.meshes.edit(0).positions) p *= 1.0f + 0.3f * p.y;  // a pear
    auto refit = bake(edited, true, false, first.get());
    CHECK(refit->geometries_refit() == 1);
    auto fresh = bake(edited);
    CHECK(fresh->geometries_refit() == 0);
    test::Rng rr(42);
    int hits = 0;
    for (int i = 0; i < 3000; ++i) {
        Ray r{Vec3(1, 2, 3) + rr.in_box(-3, 3), rr.unit_vector()};
        auto a = refit->intersect(r);
        auto b = fresh->intersect(r);
        REQUIRE(a.has_value() == b.has_value());
        if (!a) continue;
        ++hits;
        REQUIRE(a->t == b->t);
        REQUIRE(a->sp.p == b->sp.p);
    }
    CHECK(hits > 300);
    // Changing the triangles themselves rebuilds.
    SceneDesc retri = edited;
    std::swap(retri.meshes.edit(0).indices[0], retri.meshes.edit(0).indices[1]);
    auto rebuilt = bake(retri, true, false, refit.get());
    CHECK(rebuilt->geometries_refit() == 0);
    CHECK(rebuilt->geometries_built() == 1);
}
