// The BVH must find exactly the closest hit that testing every primitive finds.
#include <catch2/catch.hpp>

#include "engine/scene_desc.h"
#include "renderer/geometry/bvh.h"
#include "renderer/scene/render_scene.h"
#include "renderer/geometry/triangle.h"
#include "test_util.h"

using namespace ptcr;

namespace {

struct Soup {
    std::vector<TriangleVerts> tris;
};

Soup random_soup(test::Rng& rng, int n, float size) {
    Soup s;
    for (int i = 0; i < n; ++i) {
        Vec3 c = rng.in_box(-10, 10);
        s.tris.push_back({c + size * rng.in_box(-1, 1), c + size * rng.in_box(-1, 1), c + size * rng.in_box(-1, 1)});
    }
    return s;
}

float brute_force(const Soup& s, const Ray& r, uint32_t* prim) {
    float best = kInfinity;
    for (uint32_t i = 0; i < s.tris.size(); ++i) {
        auto h = intersect_triangle(r, best, s.tris[i].p0, s.tris[i].p1, s.tris[i].p2);
        if (h && h->t < best) { best = h->t; *prim = i; }
    }
    return best;
}

}  // namespace

TEST_CASE("BVH closest hit equals brute force on random triangle soups", "[bvh][property]") {
    test::Rng rng(42);
    for (int config = 0; config < 6; ++config) {
        const int n = std::array<int, 6>{1, 7, 64, 500, 3000, 3000}[config];
        const float size = config == 5 ? 0.02f : 1.5f;  // last: tiny scattered triangles
        Soup soup = random_soup(rng, n, size);
        std::vector<Aabb> bounds;
        for (const auto& t : soup.tris) {
            Aabb b; b.grow(t.p0); b.grow(t.p1); b.grow(t.p2);
            bounds.push_back(b);
        }
        Bvh bvh;
        bvh.build(bounds);
        REQUIRE(bvh.prim_order().size() == soup.tris.size());
        int hits = 0, ties = 0;
        for (int i = 0; i < 4000; ++i) {
            Ray r;
            r.o = rng.in_box(-15, 15);
            // Some rays aimed at a triangle, some axis-aligned, the rest random.
            if (i % 3 == 0) {
                const auto& t = soup.tris[rng.next_u64() % soup.tris.size()];
                r.d = (t.p0 + t.p1 + t.p2) / 3.0f - r.o;
            } else if (i % 7 == 0) {
                r.d = Vec3(0.0f);
                r.d[static_cast<int>(rng.next_u64() % 3)] = rng.uniform() < 0.5f ? -1.0f : 1.0f;
            } else {
                r.d = rng.unit_vector();
            }
            uint32_t prim_bf = ~0u;
            float t_bf = brute_force(soup, r, &prim_bf);
            float t_bvh = kInfinity;
            uint32_t prim_bvh = ~0u;
            bvh.traverse(r, kInfinity, [&](uint32_t p, float tmax) {
                auto h = intersect_triangle(r, tmax, soup.tris[p].p0, soup.tris[p].p1, soup.tris[p].p2);
                if (!h) return kInfinity;
                if (h->t < t_bvh) { t_bvh = h->t; prim_bvh = p; }
                return h->t;
            });
            INFO("config " << config << " ray " << i);
            REQUIRE(t_bvh == t_bf);
            if (t_bf < kInfinity) {
                ++hits;
                // Ties at exactly equal t may pick either triangle: then the BVH's triangle
                // itself must be hit at that distance (a wrong primitive reported with the
                // right t fails here).
                if (prim_bvh != prim_bf) {
                    ++ties;
                    REQUIRE(prim_bvh < soup.tris.size());
                    const auto& tv = soup.tris[prim_bvh];
                    auto h = intersect_triangle(r, kInfinity, tv.p0, tv.p1, tv.p2);
                    REQUIRE(h);
                    CHECK(h->t == t_bf);
                }
            }
            bool any = bvh.traverse_any(r, kInfinity, [&](uint32_t p, float tmax) {
                return intersect_triangle(r, tmax, soup.tris[p].p0, soup.tris[p].p1, soup.tris[p].p2).has_value();
            });
            REQUIRE(any == (t_bf < kInfinity));
        }
        if (n >= 64) CHECK(hits > 100);  // the test exercises real hits
        CHECK(ties <= hits / 20 + 2);     // exact ties are rare in a random soup
    }
}

TEST_CASE("BVH over coincident and degenerate primitives", "[bvh][property]") {
    // Many primitives with the same centroid force the fallback split.
    std::vector<Aabb> bounds(1000);
    for (auto& b : bounds) { b.grow(Vec3(-1)); b.grow(Vec3(1)); }
    Aabb empty;  // never hit, never crashes the build
    bounds.push_back(empty);
    Bvh bvh;
    bvh.build(bounds);
    REQUIRE(bvh.prim_order().size() == 1000);
    int visited = 0;
    bvh.traverse({Vec3(0, 0, -5), Vec3(0, 0, 1)}, kInfinity, [&](uint32_t, float) { ++visited; return kInfinity; });
    REQUIRE(visited == 1000);
    Bvh none;
    none.build({});
    REQUIRE(none.empty());
    none.traverse({Vec3(0), Vec3(1, 0, 0)}, kInfinity, [&](uint32_t, float) { FAIL("no prims"); return kInfinity; });
}

TEST_CASE("Render scene: BVH and brute force agree with triangles and spheres", "[bvh][property]") {
    test::Rng rng(7);
    SceneDesc s;
    MeshDesc m;
    for (int i = 0; i < 300; ++i) {
        Vec3 c = rng.in_box(-5, 5);
        for (int k = 0; k < 3; ++k) {
            m.indices.push_back(static_cast<uint32_t>(m.positions.size()));
            m.positions.push_back(c + rng.in_box(-1, 1));
        }
    }
    ObjectDesc o;
    o.mesh = s.add_mesh(m);
    s.add_object(o);
    for (int i = 0; i < 40; ++i) {
        ObjectDesc sp;
        sp.shape = ShapeKind::Sphere;
        Vec3d t(rng.in_box(-5, 5));
        Vec3d sc(rng.uniform(0.1f, 1.0f), rng.uniform(0.1f, 1.0f), rng.uniform(0.1f, 1.0f));
        if (i % 2) sc = Vec3d(sc.x);
        sp.transform = compose_trs(t, Vec3d(rng.in_box(-180, 180)), sc);
        s.add_object(sp);
    }
    Diagnostics diag;
    BakeOptions with_bvh, brute;
    brute.use_bvh = false;
    auto a = RenderScene::bake(s, with_bvh, diag);
    auto b = RenderScene::bake(s, brute, diag);
    for (int i = 0; i < 5000; ++i) {
        Ray r{rng.in_box(-8, 8), rng.unit_vector()};
        auto ha = a->intersect(r);
        auto hb = b->intersect(r);
        REQUIRE(ha.has_value() == hb.has_value());
        if (ha) {
            REQUIRE(ha->t == hb->t);
            REQUIRE(a->occluded(r, ha->t * 1.01f));
            REQUIRE(!a->occluded(r, ha->t * 0.99f));
        } else {
            REQUIRE(!a->occluded(r, kInfinity));
        }
    }
}

TEST_CASE("BVH built on several threads is identical to the single-threaded build", "[bvh][property]") {
    test::Rng rng(7);
    Soup s = random_soup(rng, 120000, 0.05f);
    std::vector<Aabb> bounds;
    for (const auto& t : s.tris) {
        Aabb b;
        b.grow(t.p0); b.grow(t.p1); b.grow(t.p2);
        bounds.push_back(b);
    }
    BvhBuildOptions serial, parallel;
    serial.threads = 1;
    parallel.threads = 4;  // forks two levels, whatever this machine has
    Bvh a, b;
    a.build(bounds, serial);
    b.build(bounds, parallel);
    REQUIRE(a.nodes().size() == b.nodes().size());
    REQUIRE(a.prim_order() == b.prim_order());
    REQUIRE(a.depth() == b.depth());
    for (size_t i = 0; i < a.nodes().size(); ++i) {
        const BvhNode &x = a.nodes()[i], &y = b.nodes()[i];
        INFO("node " << i);
        REQUIRE(x.lo == y.lo);
        REQUIRE(x.hi == y.hi);
        REQUIRE(x.offset == y.offset);
        REQUIRE(x.count == y.count);
        REQUIRE(x.axis == y.axis);
    }
    // And the parallel tree finds the brute-force closest hits.
    for (int i = 0; i < 200; ++i) {
        Ray r{rng.in_box(-12, 12), glm::normalize(rng.in_box(-1, 1))};
        uint32_t want = ~0u;
        float t_want = brute_force(s, r, &want);
        float best = kInfinity;
        uint32_t got = ~0u;
        b.traverse(r, kInfinity, [&](uint32_t prim, float t_max) {
            auto h = intersect_triangle(r, t_max, s.tris[prim].p0, s.tris[prim].p1, s.tris[prim].p2);
            if (h && h->t < best) { best = h->t; got = prim; }
            return best;
        });
        REQUIRE(best == t_want);
        if (t_want < kInfinity) REQUIRE(got == want);
    }
}
