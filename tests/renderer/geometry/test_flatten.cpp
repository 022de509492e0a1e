// The flat geometry: small mesh objects copied into one world-space BVH trace what their
// instances trace (same object, distance, material, shading data and lights), the budget picks
// the smallest meshes first, and re-baking rebuilds the flat part only when one of its pieces
// changed, with the hits of a fresh bake.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/mesh_shapes.h"
#include "renderer/geometry/ray.h"
#include "renderer/scene/render_scene.h"
#include "render_util.h"
#include "test_util.h"

using namespace ptcr;

namespace {

using test::jagged_mesh;

// Object i uses mesh a (300 triangles) when odd, the sphere mesh b (more triangles) when even;
// rotation, non-uniform scale, mirrors and translation; one quad, one analytic sphere; every
// object its own material, odd ones emissive.
SceneDesc mixed_scene(test::Rng& rng, int objects) {
    SceneDesc s;
    const MeshId a = s.add_mesh(jagged_mesh(rng, 300));
    MeshDesc ball = make_sphere_mesh(1.0f, 12, 24, 0.1f, 7);
    for (const Vec3& p : ball.positions) {  // shading attributes to carry into world space
        ball.normals.push_back(glm::normalize(p));
        ball.uvs.push_back(Vec2(0.5f + 0.5f * p.x, 0.5f + 0.5f * p.y));
    }
    const MeshId b = s.add_mesh(ball);
    for (int i = 0; i < objects; ++i) {
        ObjectDesc o;
        o.name = "o" + std::to_string(i);
        o.mesh = i % 2 ? a : b;
        Vec3d scale(rng.uniform(0.2f, 3.0f), rng.uniform(0.2f, 3.0f), rng.uniform(0.2f, 3.0f));
        if (i % 3 == 1) scale.x = -scale.x;
        o.transform = compose_trs(Vec3d(rng.in_box(-4, 4)), Vec3d(rng.in_box(-180, 180)), scale);
        o.material = s.add_material(diffuse_material("m" + std::to_string(i), Vec3(0.5f),
                                                     i % 2 ? Vec3(float(i)) : Vec3(0.0f)));
        s.add_object(o);
    }
    ObjectDesc q;
    q.shape = ShapeKind::Quad;
    q.transform = compose_trs(Vec3d(0, -5, 0), Vec3d(0), Vec3d(20));
    s.add_object(q);
    ObjectDesc sp;
    sp.shape = ShapeKind::Sphere;
    sp.transform = compose_trs(Vec3d(2, 5, 1), Vec3d(0), Vec3d(1.5));
    s.add_object(sp);
    return s;
}

std::shared_ptr<const RenderScene> bake(const SceneDesc& s, size_t flatten, const RenderScene* reuse = nullptr) {
    Diagnostics diag;
    BakeOptions opt;
    opt.flatten_triangles = flatten;
    return RenderScene::bake(s, opt, diag, reuse);
}

size_t tris(const SceneDesc& s, MeshId m) { return s.meshes[static_cast<size_t>(m)].indices.size() / 3; }

}  // namespace

TEST_CASE("Flattening: the budget takes the smallest meshes first and hits equal the instances'",
          "[flatten][instances][bvh]") {
    test::Rng rng(41);
    const int n = 10;
    SceneDesc s = mixed_scene(rng, n);
    const size_t ta = tris(s, 0), tb = tris(s, 1);
    REQUIRE(ta < tb);
    auto inst = bake(s, 0);
    REQUIRE(inst->instances().size() == size_t(n) + 1);  // the quad's flat part and every mesh object
    struct Case {
        size_t budget, instances;
    };
    const Case cases[] = {
        {ta - 1, n + 1},                 // nothing fits: the flat part holds the quad only
        {3 * ta, n + 1 - 3},             // three of the small mesh's objects
        {5 * ta + tb, n + 1 - 6},        // all five small ones, then one sphere
        {5 * ta + 5 * tb + 2, 1},        // everything (the quad is outside the budget)
        {SceneGeometry::kDefaultFlattenTriangles, 1},
    };
    for (const Case& c : cases) {
        INFO("budget " << c.budget);
        auto flat = bake(s, c.budget);
        REQUIRE(flat->instances().size() == c.instances);
        REQUIRE(flat->triangle_count() == inst->triangle_count());
        test::Rng rr(42);
        int hits = 0;
        for (int i = 0; i < 3000; ++i) {
            Ray r{rr.in_box(-9, 9), rr.unit_vector()};
            auto a = inst->intersect(r);
            auto b = flat->intersect(r);
            INFO("ray " << i);
            REQUIRE(a.has_value() == b.has_value());
            REQUIRE(flat->occluded(r, kInfinity) == b.has_value());
            if (!a) continue;
            ++hits;
            REQUIRE(b->info.object == a->info.object);
            REQUIRE(b->info.material == a->info.material);
            REQUIRE((b->info.light >= 0) == (a->info.light >= 0));
            CHECK(b->t == Approx(a->t).epsilon(1e-5).margin(2e-5));  // vertices rounded at |p| ~ 10
            CHECK(glm::dot(b->sp.ng, a->sp.ng) > 0.9999f);
            // Shading normals: per-vertex normals mapped then interpolated, against interpolated
            // then mapped; under scales up to 15:1 the two differ slightly.
            CHECK(glm::dot(b->ns, a->ns) > 0.999f);
            // Texture coordinates where the mesh has them (without, uv holds barycentrics, whose
            // order follows the winding, which a mirror flips in world space).
            REQUIRE(s.meshes[1].uvs.size() == s.meshes[1].positions.size());
            if (b->info.object >= 0 && b->info.object < n && b->info.object % 2 == 0)
            {
                INFO("uv " << a->uv.x << "," << a->uv.y << " vs " << b->uv.x << "," << b->uv.y << " object " << a->info.object);
                CHECK(glm::length(b->uv - a->uv) < 1e-4f);
            }
            // The error bound covers the difference between the two float paths.
            Vec3 p = r.o + b->t * r.d;
            CHECK(glm::length(p - b->sp.p) <= 1e-4f * (1.0f + glm::length(p)));
            // Leaving a triangle does not hit it again (a ray through the analytic sphere does).
            auto again = flat->intersect(spawn_ray(b->sp, r.d));
            if (again && b->prim < flat->triangle_count()) CHECK(again->prim != b->prim);
        }
        CHECK(hits > 1000);
        // The emitters are the same triangles with the same areas.
        REQUIRE(flat->lights().size() == inst->lights().size());
        double area_a = 0.0, area_b = 0.0;
        for (const Light& l : inst->lights()) area_a += l.area;
        for (const Light& l : flat->lights()) area_b += l.area;
        CHECK(area_b == Approx(area_a).epsilon(1e-4));
        for (const Light& l : flat->lights()) {
            if (l.kind != LightKind::Triangle) continue;
            const TriangleVerts& e = flat->emitter_triangle(l.index);
            const TriangleVerts w = flat->triangle(l.prim);
            CHECK(glm::length(e.p0 - w.p0) < 1e-5f);
        }
    }
}

TEST_CASE("Flattening: a re-bake rebuilds the flat part only when a piece of it changed",
          "[flatten][reuse]") {
    test::Rng rng(43);
    SceneDesc s = mixed_scene(rng, 8);
    const size_t budget = 4 * tris(s, 0);  // the small mesh's four objects are flat, the spheres instances
    auto first = bake(s, budget);
    REQUIRE(first->instances().size() == 5);
    REQUIRE(first->instances()[0].geom->source == nullptr);

    auto same = bake(s, budget, first.get());
    CHECK(same->instances()[0].geom == first->instances()[0].geom);
    CHECK(same->geometries_built() == 0);

    auto check_like_fresh = [&](const SceneDesc& d, const RenderScene& re) {
        CHECK(test::require_same_hits(re, *bake(d, budget), 44, test::SameHit::Exact) > 500);
    };

    // Moving an instanced object (a sphere mesh, object 2) keeps the flat part.
    SceneDesc moved_inst = s;
    moved_inst.objects[2].transform = compose_trs(Vec3d(1, 2, 3), Vec3d(0, 40, 0), Vec3d(0.7));
    auto mi = bake(moved_inst, budget, first.get());
    CHECK(mi->instances()[0].geom == first->instances()[0].geom);
    check_like_fresh(moved_inst, *mi);

    // Moving a flat object (object 3, the small mesh) rebuilds it, with a fresh bake's hits.
    SceneDesc moved_flat = s;
    moved_flat.objects[3].transform = compose_trs(Vec3d(-2, 0, 1), Vec3d(10, 0, 0), Vec3d(1.3));
    auto mf = bake(moved_flat, budget, first.get());
    CHECK(mf->instances()[0].geom != first->instances()[0].geom);
    CHECK(mf->geometries_built() == 0);  // the sphere mesh's geometry is still reused
    check_like_fresh(moved_flat, *mf);

    // Editing the small mesh (a CowList copy) rebuilds the flat part that holds it.
    SceneDesc edited = s;
    edited.meshes.edit(0).positions[0] += Vec3(0.5f);
    auto e = bake(edited, budget, first.get());
    CHECK(e->instances()[0].geom != first->instances()[0].geom);
    check_like_fresh(edited, *e);

    // Changing a flat object's material rebuilds too (materials are per triangle there).
    SceneDesc remat = s;
    remat.objects[1].material = remat.objects[2].material;
    auto rm = bake(remat, budget, first.get());
    CHECK(rm->instances()[0].geom != first->instances()[0].geom);
    test::Rng rr(45);
    int seen = 0;
    for (int i = 0; i < 3000; ++i) {
        auto h = rm->intersect(Ray{rr.in_box(-9, 9), rr.unit_vector()});
        if (h && h->info.object == 1) {
            ++seen;
            CHECK(h->info.material == render_material_index(remat, remat.objects[1].material));
        }
    }
    CHECK(seen > 10);
}

TEST_CASE("Flattening: a mesh with bad indices is reported and its good triangles kept", "[flatten][diagnostics]") {
    SceneDesc s;
    MeshDesc m = make_sphere_mesh(1.0f, 6, 12);
    const size_t good = m.indices.size() / 3;
    m.name = "broken";
    m.indices.insert(m.indices.end(), {0u, 1u, 99999u});
    ObjectDesc o;
    o.mesh = s.add_mesh(m);
    o.transform = compose_trs(Vec3d(3, 0, 0), Vec3d(0), Vec3d(2.0));
    s.add_object(o);
    Diagnostics diag;
    auto sc = RenderScene::bake(s, BakeOptions{}, diag);
    CHECK(sc->triangle_count() == good);
    CHECK(sc->instances().size() == 1);
    CHECK(sc->instances()[0].geom->source == nullptr);  // it is flat
    bool reported = false;
    for (const Diagnostic& d : diag.all())
        if (d.message.find("broken") != std::string::npos && d.message.find("1 triangles") != std::string::npos)
            reported = true;
    CHECK(reported);
    auto h = sc->intersect(Ray{Vec3(3, 0, -10), Vec3(0, 0, 1)});
    REQUIRE(h);
    CHECK(h->t == Approx(8.0f).margin(0.05f));
}

TEST_CASE("Flattening: an object above the per-object limit stays an instance", "[flatten]") {
    SceneDesc s;
    ObjectDesc big, small;
    big.mesh = s.add_mesh(make_sphere_mesh(1.0f, 130, 130));
    small.mesh = s.add_mesh(make_sphere_mesh(1.0f, 8, 16));
    REQUIRE(tris(s, big.mesh) > SceneGeometry::kFlattenObjectTriangles);
    big.transform = compose_trs(Vec3d(-3, 0, 0), Vec3d(0), Vec3d(1.0));
    small.transform = compose_trs(Vec3d(3, 0, 0), Vec3d(0), Vec3d(1.0));
    s.add_object(big);
    s.add_object(small);
    auto sc = bake(s, size_t(1) << 30);
    REQUIRE(sc->instances().size() == 2);
    CHECK(sc->instances()[0].geom->source == nullptr);          // the small one, flat
    CHECK(sc->instances()[1].geom->source == s.meshes.shared(0));  // the big one, an instance
    auto hb = sc->intersect(Ray{Vec3(-3, 0, -10), Vec3(0, 0, 1)});
    auto hs = sc->intersect(Ray{Vec3(3, 0, -10), Vec3(0, 0, 1)});
    REQUIRE(hb);
    REQUIRE(hs);
    CHECK(hb->info.object == 0);
    CHECK(hs->info.object == 1);
}

TEST_CASE("Flattening: the object being edited stays an instance, so moving it keeps the flat part",
          "[flatten][reuse]") {
    test::Rng rng(47);
    SceneDesc s = mixed_scene(rng, 8);
    Diagnostics diag;
    BakeOptions opt;
    opt.keep_instanced = 3;  // a small-mesh object, flat otherwise
    auto first = RenderScene::bake(s, opt, diag);
    auto all_flat = bake(s, SceneGeometry::kDefaultFlattenTriangles);
    REQUIRE(all_flat->instances().size() == 1);
    REQUIRE(first->instances().size() == 2);
    CHECK(first->instances()[1].object == 3);
    // Dragging it: every step re-bakes with the previous bake; the flat part stays.
    SceneDesc moved = s;
    const RenderScene* prev = first.get();
    std::shared_ptr<const RenderScene> step;
    for (int i = 0; i < 3; ++i) {
        moved.objects[3].transform = compose_trs(Vec3d(0.3 * i, 1, -1), Vec3d(10.0 * i, 0, 0), Vec3d(0.9));
        step = RenderScene::bake(moved, opt, diag, prev);
        CHECK(step->instances()[0].geom == first->instances()[0].geom);
        CHECK(step->geometries_built() == 0);
        prev = step.get();
    }
    // The same hits as a fresh bake of the moved scene with the same options, and the same
    // objects as the all-flat bake (whose floats differ slightly).
    auto fresh = RenderScene::bake(moved, opt, diag);
    auto flat = bake(moved, SceneGeometry::kDefaultFlattenTriangles);
    CHECK(test::require_same_hits(*step, *fresh, 48, test::SameHit::Exact) > 500);
    CHECK(test::require_same_hits(*step, *flat, 48, test::SameHit::Object) > 500);
}

TEST_CASE("A scene larger than the memory budget is refused with the numbers, baked empty", "[bake][memory]") {
    test::Rng rng(3);
    SceneDesc s;
    ObjectDesc o;
    o.mesh = s.add_mesh(jagged_mesh(rng, 5000));
    s.add_object(o);
    BakeOptions tight;
    tight.memory_budget = 4096;  // bytes: far below 5000 triangles
    Diagnostics d;
    auto scene = RenderScene::bake(s, tight, d);
    REQUIRE(scene);
    CHECK(d.has_errors());
    bool named = false;
    for (const auto& m : d.all()) named = named || (m.message.find("5000 triangles") != std::string::npos &&
                                                    m.message.find("needs about") != std::string::npos);
    CHECK(named);
    CHECK(scene->triangle_count() == 0);
    BakeOptions roomy;
    roomy.memory_budget = uint64_t(1) << 30;
    Diagnostics d2;
    auto ok = RenderScene::bake(s, roomy, d2);
    CHECK_FALSE(d2.has_errors());
    CHECK(ok->triangle_count() == 5000);
}
