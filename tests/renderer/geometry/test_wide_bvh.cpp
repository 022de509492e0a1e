// The wide SIMD BVH: the same closest hit as brute force, any-hit consistent with closest hit,
// and the SIMD paths identical to the scalar path (prim, t and barycentrics, bit for bit). Each
// traversal path is forced in turn: 4-wide nodes (SSE2), 8-wide nodes (AVX2, where the CPU has
// it), and the scalar path on either.
#include <catch2/catch.hpp>

#include <cstring>

#include "engine/mesh_shapes.h"
#include "engine/scene_desc.h"
#include "renderer/scene/render_scene.h"
#include "renderer/geometry/sphere.h"
#include "renderer/geometry/triangle.h"
#include "renderer/geometry/wide_bvh.h"
#include "test_util.h"

using namespace ptcr;

namespace {

// Random triangles of mixed sizes, some degenerate (repeated or collinear vertices), then a
// grid of unit squares in z = 0.5 whose shared, axis-aligned edges axis-aligned rays graze:
// add(a, b, c) for each.
template <class Add>
void random_triangles(test::Rng& rng, int ntri, Add&& add) {
    for (int i = 0; i < ntri; ++i) {
        Vec3 c = rng.in_box(-5, 5);
        float size = i % 3 == 0 ? 0.05f : (i % 3 == 1 ? 0.5f : 2.0f);
        Vec3 a = c + size * rng.in_box(-1, 1), b = c + size * rng.in_box(-1, 1), d = c + size * rng.in_box(-1, 1);
        if (i % 17 == 0) b = a;                   // degenerate: repeated vertex
        if (i % 19 == 0) d = a + 2.0f * (b - a);  // degenerate: collinear
        add(a, b, d);
    }
    for (int y = -3; y < 3; ++y)
        for (int x = -3; x < 3; ++x) {
            Vec3 p(float(x), float(y), 0.5f);
            add(p, p + Vec3(1, 0, 0), p + Vec3(1, 1, 0));
            add(p, p + Vec3(1, 1, 0), p + Vec3(0, 1, 0));
        }
}

// random_triangles as one mesh, and spheres under random transforms.
SceneDesc random_scene(test::Rng& rng, int ntri, int nspheres) {
    SceneDesc s;
    MeshDesc m;
    random_triangles(rng, ntri, [&](Vec3 a, Vec3 b, Vec3 c) {
        for (const Vec3& p : {a, b, c}) {
            m.indices.push_back(static_cast<uint32_t>(m.positions.size()));
            m.positions.push_back(p);
        }
    });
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
            int ties = 0;
            test::Rng rr(100 + uint64_t(trial));
            for (int i = 0; i < 4000; ++i) {
                Ray r = random_ray(rr, i);
                auto hw = wide->intersect(r);
                auto hb = brute->intersect(r);
                INFO("trial " << trial << " ray " << i << " scalar " << scalar);
                REQUIRE(hw.has_value() == hb.has_value());
                if (!hw) continue;
                REQUIRE(hw->t == hb->t);
                // Same primitive and point, unless another primitive lies at exactly the same
                // distance (a tie): then the wide BVH's primitive must itself be hit there.
                if (hw->prim != hb->prim) {
                    ++ties;
                    if (hw->prim < wide->triangle_count()) {
                        const TriangleVerts tv = wide->triangle(hw->prim);
                        auto h = intersect_triangle(r, kInfinity, tv.p0, tv.p1, tv.p2);
                        REQUIRE(h);
                        CHECK(std::fabs(h->t - hw->t) <= 1e-4f * hw->t);
                    }
                } else {
                    REQUIRE(hw->sp.p == hb->sp.p);
                }
            }
            CHECK(ties <= 40);  // exact ties are rare among 4000 random rays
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

TEST_CASE("Wide BVH in a scene: SIMD and scalar traversal give bit-identical hits", "[bvh][wide][property]") {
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
    std::vector<Aabb> boxes;
    for (const TriangleVerts& t : g.tris) {
        Aabb b;
        b.grow(t.p0); b.grow(t.p1); b.grow(t.p2);
        boxes.push_back(b);
    }
    Bvh bin;
    bin.build(boxes);
    WideBvh w;
    w.build(bin, &g.tris[0].p0, g.size());
    WideBvhStats st = w.stats();
    REQUIRE(st.lanes_used == bin.prim_order().size());
    REQUIRE(st.nodes < bin.nodes().size() / 2);
    REQUIRE(st.sah_cost > 1.0);
    // The render scene's one-call build makes the same tree.
    CHECK(g.bvh.stats().nodes == st.nodes);
    CHECK(g.bvh.stats().lanes_used == st.lanes_used);
}

// ---- WideBvh on its own, each traversal path forced ------------------------------------------
namespace {

// Triangles (three vertices each) then spheres, as RenderScene lays them out.
struct Soup {
    std::vector<Vec3> verts;
    std::vector<SphereShape> spheres;
    std::vector<Aabb> bounds;
    uint32_t ntri = 0;
};

Soup random_soup(test::Rng& rng, int ntri, int nspheres) {
    Soup s;
    random_triangles(rng, ntri, [&](Vec3 a, Vec3 b, Vec3 c) { s.verts.insert(s.verts.end(), {a, b, c}); });
    s.ntri = static_cast<uint32_t>(s.verts.size() / 3);
    for (uint32_t t = 0; t < s.ntri; ++t) {
        Aabb b;
        for (int k = 0; k < 3; ++k) b.grow(s.verts[3 * t + uint32_t(k)]);
        s.bounds.push_back(b);
    }
    for (int i = 0; i < nspheres; ++i) {
        Vec3d sc(rng.uniform(0.1f, 1.0f), rng.uniform(0.1f, 1.0f), rng.uniform(0.1f, 1.0f));
        s.spheres.push_back(SphereShape::from_transform(
            compose_trs(Vec3d(rng.in_box(-5, 5)), Vec3d(rng.in_box(-180, 180)), sc)));
        s.bounds.push_back(s.spheres.back().bounds());
    }
    return s;
}

float soup_sphere(void* ctx, uint32_t prim, const Ray& ray, float t_max) {
    const auto& s = *static_cast<const Soup*>(ctx);
    auto h = intersect_sphere(s.spheres[prim - s.ntri], ray, t_max);
    return h ? h->t : kInfinity;
}

OtherPrimTest spheres_of(const Soup& s) { return {&soup_sphere, const_cast<Soup*>(&s)}; }

// Every primitive, in index order: the reference.
WideHit brute_force(const Soup& s, const Ray& ray, float t_max) {
    WideHit best;
    const bool conservative = ray.skip_prim == kNoPrim;
    for (uint32_t p = 0; p < s.ntri; ++p) {
        if (p == ray.skip_prim || p == ray.skip_prim_end) continue;
        const Vec3* v = &s.verts[3 * size_t(p)];
        if (auto h = intersect_triangle(ray, t_max, v[0], v[1], v[2], conservative)) {
            t_max = h->t;
            best = {h->t, p, h->b1, h->b2};
        }
    }
    for (uint32_t i = 0; i < s.spheres.size(); ++i) {
        float t = soup_sphere(const_cast<Soup*>(&s), s.ntri + i, ray, t_max);
        if (t < t_max) { t_max = t; best = {t, s.ntri + i, 0.0f, 0.0f}; }
    }
    return best;
}

struct Path {
    WideWidth width;
    bool scalar;
    const char* name;
};
constexpr Path kPaths[] = {{WideWidth::Four, false, "4-wide SSE2"}, {WideWidth::Four, true, "4-wide scalar"},
                           {WideWidth::Eight, false, "8-wide AVX2"}, {WideWidth::Eight, true, "8-wide scalar"}};

// The tree for `path`, or nothing when this CPU cannot run it (8-wide needs AVX2).
bool build_for(const Path& path, const Soup& s, WideBvh& w) {
    WideBvh::BuildOptions opt;
    opt.width = path.width;
    opt.binary.threads = 2;
    w.build(s.bounds, s.verts.empty() ? nullptr : s.verts.data(), s.ntri, opt);
    const int want = path.width == WideWidth::Eight ? 8 : 4;
    if (w.width() != want) {
        WARN("this CPU has no AVX2: the " << path.name << " path is not tested");
        return false;
    }
    return true;
}

}  // namespace

TEST_CASE("WideBvh: every forced path finds the brute-force closest hit", "[bvh][wide][property]") {
    test::Rng rng(31);
    for (int trial = 0; trial < 2; ++trial) {
        Soup s = random_soup(rng, 300 + 1500 * trial, 12 * trial);
        for (const Path& path : kPaths) {
            WideBvh w;
            if (!build_for(path, s, w)) continue;
            test::Rng rr(200 + uint64_t(trial));
            int hits = 0;
            for (int i = 0; i < 3000; ++i) {
                Ray r = random_ray(rr, i);
                const float t_max = i % 5 == 0 ? rr.uniform(0.5f, 6.0f) : kInfinity;
                WideHit hw, hb = brute_force(s, r, t_max);
                bool found = w.intersect(r, t_max, &hw, spheres_of(s), path.scalar);
                INFO(path.name << ", trial " << trial << ", ray " << i);
                REQUIRE(found == (hb.prim != kNoPrim));
                if (!found) continue;
                ++hits;
                REQUIRE(hw.t == hb.t);
                if (hw.prim == hb.prim) {  // else a tie at exactly the same distance
                    REQUIRE(hw.b1 == hb.b1);
                    REQUIRE(hw.b2 == hb.b2);
                }
            }
            CHECK(hits > 400);  // the rays do meet the geometry
        }
    }
}

TEST_CASE("WideBvh: any-hit agrees with closest hit on every forced path", "[bvh][wide][property]") {
    test::Rng rng(32);
    Soup s = random_soup(rng, 2000, 15);
    for (const Path& path : kPaths) {
        WideBvh w;
        if (!build_for(path, s, w)) continue;
        test::Rng rr(7);
        for (int i = 0; i < 3000; ++i) {
            Ray r = random_ray(rr, i);
            WideHit h;
            bool found = w.intersect(r, kInfinity, &h, spheres_of(s), path.scalar);
            INFO(path.name << ", ray " << i);
            REQUIRE(w.occluded(r, kInfinity, spheres_of(s), path.scalar) == found);
            if (!found) continue;
            REQUIRE(w.occluded(r, h.t * 1.001f, spheres_of(s), path.scalar));
            REQUIRE(!w.occluded(r, h.t * 0.999f, spheres_of(s), path.scalar));
        }
    }
}

TEST_CASE("WideBvh: all forced paths give bit-identical hits, also for spawned rays", "[bvh][wide][property]") {
    test::Rng rng(33);
    Soup s = random_soup(rng, 4000, 10);
    std::vector<WideBvh> trees(std::size(kPaths));
    std::vector<const Path*> paths;
    for (size_t k = 0; k < std::size(kPaths); ++k)
        if (build_for(kPaths[k], s, trees[k])) paths.push_back(&kPaths[k]);
    test::Rng rr(8);
    int spawned = 0;
    for (int i = 0; i < 6000; ++i) {
        Ray r = random_ray(rr, i);
        // Half the rays leave a triangle's interior and skip it (the relaxed t bound of ray.h).
        if (i % 2) {
            uint32_t p = uint32_t(rr.uniform() * float(s.ntri)) % s.ntri;
            const Vec3* v = &s.verts[3 * size_t(p)];
            float u = rr.uniform(0.1f, 0.4f), w2 = rr.uniform(0.1f, 0.4f);
            r = Ray{v[0] + u * (v[1] - v[0]) + w2 * (v[2] - v[0]), rr.unit_vector(), p};
            ++spawned;
        }
        WideHit ref;
        bool ref_found = false;
        for (size_t k = 0; k < paths.size(); ++k) {
            const size_t tree = size_t(paths[k] - kPaths);
            WideHit h;
            bool found = trees[tree].intersect(r, kInfinity, &h, spheres_of(s), paths[k]->scalar);
            INFO(paths[k]->name << ", ray " << i);
            REQUIRE(trees[tree].occluded(r, kInfinity, spheres_of(s), paths[k]->scalar) == found);
            if (k == 0) { ref = h; ref_found = found; continue; }
            REQUIRE(found == ref_found);
            REQUIRE(h.t == ref.t);
            // The scalar path walks the same tree as the SIMD one: the same primitive even on a
            // tie. Another width may meet a tie (same t) in another order.
            if (paths[k]->width == paths[k - 1]->width && paths[k]->scalar) {
                WideHit hs;
                trees[tree - 1].intersect(r, kInfinity, &hs, spheres_of(s), false);
                REQUIRE(h.prim == hs.prim);
                REQUIRE(h.b1 == hs.b1);
                REQUIRE(h.b2 == hs.b2);
            }
            if (h.prim == ref.prim) {
                REQUIRE(h.b1 == ref.b1);
                REQUIRE(h.b2 == ref.b2);
            }
        }
        if (ref_found && r.skip_prim != kNoPrim) REQUIRE(ref.prim != r.skip_prim);
    }
    CHECK(spawned > 2000);
}

TEST_CASE("WideBvh: the one-call build equals collapsing a kept binary tree", "[bvh][wide]") {
    test::Rng rng(34);
    Soup s = random_soup(rng, 3000, 20);
    for (WideWidth width : {WideWidth::Four, WideWidth::Eight}) {
        Bvh bin;
        bin.build(s.bounds);
        WideBvh a, b;
        a.build(bin, s.verts.data(), s.ntri, width);
        WideBvh::BuildOptions opt;
        opt.width = width;
        b.build(s.bounds, s.verts.data(), s.ntri, opt);
        WideBvhStats sa = a.stats(), sb = b.stats();
        REQUIRE(sa.width == sb.width);
        REQUIRE(sa.nodes == sb.nodes);
        REQUIRE(sa.packets == sb.packets);
        REQUIRE(sa.sah_cost == sb.sah_cost);
        REQUIRE(sa.lanes_used == s.bounds.size());  // every primitive in exactly one lane
        test::Rng rr(9);
        for (int i = 0; i < 500; ++i) {
            Ray r = random_ray(rr, i);
            WideHit ha, hb;
            REQUIRE(a.intersect(r, kInfinity, &ha, spheres_of(s)) == b.intersect(r, kInfinity, &hb, spheres_of(s)));
            REQUIRE(ha.prim == hb.prim);
            REQUIRE(ha.t == hb.t);
        }
    }
}

TEST_CASE("WideBvh: the collapse on several threads writes the same bytes as on one", "[bvh][wide]") {
    // Large enough that subtrees under the root split again (the collapse forks from 16384
    // primitives) and that the tree is on huge pages (over 2 MiB).
    test::Rng rng(35);
    Soup s = random_soup(rng, 300000, 30);
    Bvh bin;
    bin.build(s.bounds);
    for (WideWidth width : {WideWidth::Four, WideWidth::Eight}) {
        WideBvh one;
        one.build(bin, s.verts.data(), s.ntri, width, 1);
        REQUIRE(one.storage_lines() * sizeof(WideBvh::Line) > (size_t(2) << 20));
        for (int threads : {2, 3, 4, 7, 16, 33}) {  // 16 and 33: single children with threads to spare fork again
            INFO("width " << one.width() << ", threads " << threads);
            WideBvh many;
            many.build(bin, s.verts.data(), s.ntri, width, threads);
            REQUIRE(many.storage_lines() == one.storage_lines());
            CHECK(std::memcmp(many.storage(), one.storage(), one.storage_lines() * sizeof(WideBvh::Line)) == 0);
        }
        WideBvhStats st = one.stats();
        CHECK(st.lanes_used == s.bounds.size());
        CHECK(st.bytes == one.storage_lines() * sizeof(WideBvh::Line));  // every line is a node or a packet
    }
}

TEST_CASE("WideBvh: traversal cost counts the nodes visited and primitives tested", "[bvh][wide]") {
    test::Rng rng(35);
    Soup s = random_soup(rng, 3000, 10);
    uint64_t total[2] = {0, 0};
    int k = 0;
    for (WideWidth width : {WideWidth::Four, WideWidth::Eight}) {
        WideBvh w;
        if (!build_for(width == WideWidth::Four ? kPaths[0] : kPaths[2], s, w)) return;
        const WideBvhStats st = w.stats();
        test::Rng rr(10);
        for (int i = 0; i < 2000; ++i) {
            Ray r = random_ray(rr, i);
            WideHit h;
            bool found = w.intersect(r, kInfinity, &h, spheres_of(s));
            uint32_t cost = w.traversal_cost(r, kInfinity, spheres_of(s));
            INFO("width " << w.width() << ", ray " << i);
            REQUIRE(cost >= 1);  // the root
            if (found) REQUIRE(cost >= 2);  // and at least the primitive hit
            REQUIRE(cost <= st.nodes + st.lanes_used);
            total[k] += cost;
        }
        // A ray that misses the root's children entirely visits the root only.
        REQUIRE(w.traversal_cost(Ray{Vec3(100, 100, 100), Vec3(1, 0, 0)}, kInfinity, spheres_of(s)) == 1);
        ++k;
    }
    // Eight-wide nodes: fewer nodes on the way down, about as many primitives.
    CHECK(total[1] < total[0]);
}

TEST_CASE("WideBvh with spatial splits (SBVH) finds the brute-force closest hit", "[bvh][wide][sbvh][property]") {
    test::Rng rng(36);
    Soup s = random_soup(rng, 1500, 10);
    // Long thin slivers across the scene: the case spatial splits are for.
    for (int i = 0; i < 60; ++i) {
        Vec3 a = rng.in_box(-5, 5), b = rng.in_box(-5, 5);
        Vec3 c = a + 0.05f * rng.in_box(-1, 1);
        s.verts.insert(s.verts.begin() + 3 * std::ptrdiff_t(s.ntri), {a, b, c});
        Aabb box;
        box.grow(a); box.grow(b); box.grow(c);
        s.bounds.insert(s.bounds.begin() + s.ntri, box);
        ++s.ntri;
    }
    for (WideWidth width : {WideWidth::Four, WideWidth::Eight}) {
        WideBvh::BuildOptions opt;
        opt.width = width;
        opt.binary.spatial_split_alpha = 1e-5f;
        WideBvh w;
        w.build(s.bounds, s.verts.data(), s.ntri, opt);
        WideBvhStats st = w.stats();
        INFO("width " << w.width());
        REQUIRE(st.lanes_used > s.bounds.size());  // some primitives are referenced twice
        WideBvh plain;
        WideBvh::BuildOptions popt;
        popt.width = width;
        plain.build(s.bounds, s.verts.data(), s.ntri, popt);
        CHECK(st.sah_cost < plain.stats().sah_cost);  // what the splits are for
        test::Rng rr(11);
        for (int i = 0; i < 4000; ++i) {
            Ray r = random_ray(rr, i);
            for (bool scalar : {false, true}) {
                WideHit hw, hb = brute_force(s, r, kInfinity);
                bool found = w.intersect(r, kInfinity, &hw, spheres_of(s), scalar);
                INFO("ray " << i << " scalar " << scalar);
                REQUIRE(found == (hb.prim != kNoPrim));
                REQUIRE(w.occluded(r, kInfinity, spheres_of(s), scalar) == found);
                if (found) REQUIRE(hw.t == hb.t);
            }
        }
    }
}
