// The 4-wide SIMD BVH: the same closest hit as brute force, any-hit consistent with closest
// hit, and the SSE2 path identical to the scalar path (prim, t and barycentrics, bit for bit).
#include <catch2/catch.hpp>

#include "engine/mesh_shapes.h"
#include "engine/scene_desc.h"
#include "renderer/render_scene.h"
#include "renderer/wide_bvh.h"
#include "test_util.h"

using namespace ptcr;

namespace {

// Random triangles of mixed sizes, some degenerate (repeated or collinear vertices), an
// axis-aligned grid whose edges axis-aligned rays graze, and spheres under random transforms.
SceneDesc random_scene(test::Rng& rng, int ntri, int nspheres) {
    SceneDesc s;
    MeshDesc m;
    auto add = [&](Vec3 a, Vec3 b, Vec3 c) {
        for (const Vec3& p : {a, b, c}) {
            m.indices.push_back(static_cast<uint32_t>(m.positions.size()));
            m.positions.push_back(p);
        }
    };
    for (int i = 0; i < ntri; ++i) {
        Vec3 c = rng.in_box(-5, 5);
        float size = i % 3 == 0 ? 0.05f : (i % 3 == 1 ? 0.5f : 2.0f);
        Vec3 a = c + size * rng.in_box(-1, 1), b = c + size * rng.in_box(-1, 1), d = c + size * rng.in_box(-1, 1);
        if (i % 17 == 0) b = a;                      // degenerate: repeated vertex
        if (i % 19 == 0) d = a + 2.0f * (b - a);     // degenerate: collinear
        add(a, b, d);
    }
    for (int y = -3; y < 3; ++y)  // a grid of unit squares in the plane z = 0.5
        for (int x = -3; x < 3; ++x) {
            Vec3 p(float(x), float(y), 0.5f);
            add(p, p + Vec3(1, 0, 0), p + Vec3(1, 1, 0));
            add(p, p + Vec3(1, 1, 0), p + Vec3(0, 1, 0));
        }
    ObjectDesc o;
    o.mesh = s.add_mesh(m);
    s.add_object(o);
    for (int i = 0; i < nspheres; ++i) {
        ObjectDesc sp;
        sp.shape = ShapeKind::Sphere;
        Vec3d sc(rng.uniform(0.1f, 1.0f), rng.uniform(0.1f, 1.0f), rng.uniform(0.1f, 1.0f));
        sp.transform = compose_trs(Vec3d(rng.in_box(-5, 5)), Vec3d(rng.in_box(-180, 180)), sc);
        s.add_object(sp);
    }
    return s;
}

Ray random_ray(test::Rng& rng, int i) {
    Ray r{rng.in_box(-7, 7), rng.unit_vector()};
    if (i % 4 == 0) {  // axis-aligned, from integer and half-integer positions (grid edges)
        int axis = i / 4 % 3;
        r.d = Vec3(0.0f);
        r.d[axis] = (i / 12) % 2 ? 1.0f : -1.0f;
        if (i % 8 == 0) r.o = glm::round(r.o);
    }
    return r;
}

std::shared_ptr<const RenderScene> bake(const SceneDesc& s, bool use_bvh, bool scalar) {
    Diagnostics diag;
    BakeOptions opt;
    opt.use_bvh = use_bvh;
    opt.scalar_traversal = scalar;
    return RenderScene::bake(s, opt, diag);
}

}  // namespace

TEST_CASE("Wide BVH closest hit equals brute force (SIMD and scalar paths)", "[bvh][wide][property]") {
    test::Rng rng(21);
    for (int trial = 0; trial < 3; ++trial) {
        SceneDesc s = random_scene(rng, 200 + 700 * trial, 10 * trial);
        auto brute = bake(s, false, false);
        for (bool scalar : {false, true}) {
            auto wide = bake(s, true, scalar);
            test::Rng rr(100 + uint64_t(trial));
            for (int i = 0; i < 4000; ++i) {
                Ray r = random_ray(rr, i);
                auto hw = wide->intersect(r);
                auto hb = brute->intersect(r);
                INFO("trial " << trial << " ray " << i << " scalar " << scalar);
                REQUIRE(hw.has_value() == hb.has_value());
                if (!hw) continue;
                REQUIRE(hw->t == hb->t);
                // Same primitive, unless another one lies at exactly the same distance (a tie).
                if (hw->prim != hb->prim) REQUIRE(hw->t == hb->t);
                else REQUIRE(hw->sp.p == hb->sp.p);
            }
        }
    }
}

TEST_CASE("Wide BVH any-hit agrees with the existence of a closest hit", "[bvh][wide][property]") {
    test::Rng rng(22);
    SceneDesc s = random_scene(rng, 1500, 20);
    for (bool scalar : {false, true}) {
        auto sc = bake(s, true, scalar);
        test::Rng rr(5);
        for (int i = 0; i < 4000; ++i) {
            Ray r = random_ray(rr, i);
            auto h = sc->intersect(r);
            INFO("ray " << i << " scalar " << scalar);
            REQUIRE(sc->occluded(r, kInfinity) == h.has_value());
            if (h) {
                REQUIRE(sc->occluded(r, h->t * 1.001f));
                // Nothing before the closest hit (the bound on t keeps ties out).
                REQUIRE(!sc->occluded(r, h->t * 0.999f));
            }
        }
    }
}

TEST_CASE("Wide BVH: SSE2 and scalar traversal give bit-identical hits", "[bvh][wide][property]") {
    if (!WideBvh::has_simd()) { WARN("built without SSE2: only the scalar path exists"); return; }
    test::Rng rng(23);
    SceneDesc s = random_scene(rng, 3000, 15);
    // A closed jittered sphere mesh: rays from inside hit shared edges and vertices.
    ObjectDesc ball;
    ball.mesh = s.add_mesh(make_sphere_mesh(1.5f, 24, 48, 0.15f, 3));
    s.add_object(ball);
    auto simd = bake(s, true, false);
    auto scal = bake(s, true, true);
    test::Rng rr(6);
    int hits = 0, spawned = 0;
    for (int i = 0; i < 20000; ++i) {
        Ray r = i % 2 ? random_ray(rr, i) : Ray{rr.unit_vector() * rr.uniform(0.0f, 1.2f), rr.unit_vector()};
        auto a = simd->intersect(r);
        auto b = scal->intersect(r);
        INFO("ray " << i);
        REQUIRE(a.has_value() == b.has_value());
        REQUIRE(simd->occluded(r, kInfinity) == scal->occluded(r, kInfinity));
        if (!a) continue;
        ++hits;
        REQUIRE(a->prim == b->prim);
        REQUIRE(a->t == b->t);
        REQUIRE(a->sp.p == b->sp.p);  // from the barycentrics
        // A secondary ray leaving the hit (skips its triangle, relaxed t bound): same again.
        Ray s2 = spawn_ray(a->sp, rr.unit_vector());
        auto a2 = simd->intersect(s2);
        auto b2 = scal->intersect(s2);
        REQUIRE(a2.has_value() == b2.has_value());
        if (a2) {
            ++spawned;
            REQUIRE(a2->prim == b2->prim);
            REQUIRE(a2->t == b2->t);
            if (a->sp.planar_prim != kNoPrim) REQUIRE(a2->prim != a->prim);  // spheres may be re-entered
        }
    }
    CHECK(hits > 5000);
    CHECK(spawned > 1000);
}

TEST_CASE("Forced scalar fallback: closed meshes stay watertight", "[bvh][wide][watertight]") {
    SceneDesc s;
    ObjectDesc ball;
    ball.mesh = s.add_mesh(make_sphere_mesh(1.0f, 24, 48, 0.15f, 3));
    s.add_object(ball);
    for (bool scalar : {true, false}) {
        auto sc = bake(s, true, scalar);
        test::Rng rng(11);
        int misses = 0, rehits = 0;
        for (int i = 0; i < 20000; ++i) {
            Ray r{rng.unit_vector() * (0.8f * std::cbrt(rng.uniform())), rng.unit_vector()};
            auto h = sc->intersect(r);
            if (!h) { ++misses; continue; }
            // Going back inside must hit the mesh again, and never the triangle it leaves.
            auto h2 = sc->intersect(spawn_ray(h->sp, -r.d));
            if (!h2 || h2->prim == h->prim) ++rehits;
        }
        INFO("scalar " << scalar);
        REQUIRE(misses == 0);
        REQUIRE(rehits == 0);
    }
}

TEST_CASE("Wide BVH collapses the binary tree: every primitive in exactly one lane", "[bvh][wide]") {
    test::Rng rng(24);
    SceneDesc s = random_scene(rng, 5000, 30);
    auto sc = bake(s, true, false);
    REQUIRE(!sc->instances().empty());
    const MeshGeometry& g = *sc->instances()[0].geom;
    WideBvhStats st = g.bvh.stats();
    REQUIRE(st.lanes_used == g.binary.prim_order().size());
    REQUIRE(st.nodes < g.binary.nodes().size() / 2);
    REQUIRE(st.sah_cost > 1.0);
}
