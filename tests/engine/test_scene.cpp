// Scene description, loading and baking: built-ins bake cleanly, bad data becomes diagnostics.
#include <catch2/catch.hpp>

#include <map>

#include "engine/builtin_scenes.h"
#include "engine/mesh_shapes.h"
#include "engine/scene_loader.h"
#include "renderer/scene/render_scene.h"

using namespace ptcr;

TEST_CASE("Every built-in scene loads and bakes without errors", "[scene]") {
    for (const auto& b : builtin_scenes()) {
        LoadResult r = load_scene("builtin:" + b.name);
        INFO(b.name);
        REQUIRE(r.scene);
        REQUIRE_FALSE(r.diagnostics.has_errors());
        Diagnostics d;
        auto s = RenderScene::bake(*r.scene, {}, d);
        REQUIRE(d.all().empty());
        REQUIRE(!s->bounds().empty());
        REQUIRE(!r.scene->cameras.empty());
    }
}

TEST_CASE("The Cornell box has its measured geometry and one area light", "[scene]") {
    SceneDesc c = make_cornell_box();
    Diagnostics d;
    auto s = RenderScene::bake(c, {}, d);
    REQUIRE(s->triangle_count() == 36);  // 5 walls + light + 2 blocks of 5... x2 triangles
    REQUIRE(s->lights().size() == 2);    // the light quad's two triangles
    CHECK(s->bounds().hi.y == Approx(0.5488f));
    for (const Light& l : s->lights()) {
        // Faces down into the box.
        const TriangleVerts& t = s->emitter_triangle(l.index);
        Vec3 n = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
        CHECK(n.y < 0);
    }
    REQUIRE(s->effects().has(Effect::EmissiveGeometry));
    REQUIRE_FALSE(s->effects().has(Effect::Background));
}

TEST_CASE("Loader errors are data with the file and a message", "[scene]") {
    LoadResult r = load_scene("builtin:nope");
    REQUIRE_FALSE(r.scene);
    REQUIRE(r.diagnostics.has_errors());
    std::string msg = format_diagnostic(r.diagnostics.all()[0]);
    CHECK(msg.find("error: builtin:nope: unknown built-in scene 'nope'") == 0);
    CHECK(msg.find("cornell") != std::string::npos);  // lists what exists
    LoadResult m = load_scene("/no/such/file.gltf");
    REQUIRE_FALSE(m.scene);
    CHECK(format_diagnostic(m.diagnostics.all()[0]) == "error: /no/such/file.gltf: no such file");
    Diagnostic withline{Severity::Warning, {"a.json", 12}, "bad"};
    CHECK(format_diagnostic(withline) == "warning: a.json:12: bad");
}

TEST_CASE("Baking skips broken pieces with warnings and never crashes", "[scene]") {
    SceneDesc s;
    s.name = "broken";
    MeshDesc m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {NAN, 0, 0}};
    m.indices = {0, 1, 2, 0, 1, 7, 0, 1, 3, 0, 1};  // out of range, NaN vertex, a partial triangle
    ObjectDesc o;
    o.mesh = s.add_mesh(m);
    s.add_object(o);
    ObjectDesc bad_mesh;
    bad_mesh.mesh = 42;
    s.add_object(bad_mesh);
    ObjectDesc bad_xf;
    bad_xf.shape = ShapeKind::Sphere;
    bad_xf.transform[0][0] = INFINITY;
    s.add_object(bad_xf);
    ObjectDesc flat;
    flat.shape = ShapeKind::Sphere;
    flat.transform = scale_matrix({1, 0, 1});
    s.add_object(flat);
    ObjectDesc bad_mat;
    bad_mat.shape = ShapeKind::Sphere;
    bad_mat.material = 99;
    s.add_object(bad_mat);
    s.add_material(diffuse_material("neg", Vec3(-1.0f, 2.0f, NAN), Vec3(NAN), false));
    Diagnostics d;
    auto r = RenderScene::bake(s, {}, d);
    REQUIRE(r->triangle_count() == 1);
    REQUIRE(r->sphere_count() == 1);
    REQUIRE(r->lights().empty());
    REQUIRE(d.all().size() >= 5);
    REQUIRE_FALSE(d.has_errors());
    CHECK(r->material(1).base_color == Vec3(0.0f, 1.0f, 0.0f));
}

TEST_CASE("Procedural meshes are closed and outward facing", "[scene]") {
    for (const MeshDesc& m : {make_sphere_mesh(1.0f, 8, 12), make_box_mesh()}) {
        // Every edge is shared by exactly two triangles in opposite directions (for the sphere;
        // the box has split vertices per face, so check orientation only).
        double signed_volume = 0;
        for (size_t t = 0; t < m.indices.size(); t += 3) {
            Vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
            signed_volume += double(glm::dot(a, glm::cross(b, c))) / 6.0;
        }
        CHECK(signed_volume > 0);  // outward winding encloses positive volume
    }
    MeshDesc s = make_sphere_mesh(1.0f, 8, 12);
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (size_t t = 0; t < s.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) edges[{s.indices[t + k], s.indices[t + (k + 1) % 3]}]++;
    for (const auto& [e, n] : edges) {
        REQUIRE(n == 1);
        REQUIRE(edges.count({e.second, e.first}) == 1);
    }
}
