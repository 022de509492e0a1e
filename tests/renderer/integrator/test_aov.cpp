// AOVs and debug views: the first visible surface, through smooth mirrors, with known values.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/builtin_scenes.h"
#include "engine/mesh_shapes.h"
#include "renderer/integrator/aov.h"
#include "renderer/scene/render_scene.h"

using namespace ptcr;

namespace {

// A red diffuse quad facing +Z at z = 0 (2x2), seen from (0, 0, 4); optionally a mirror.
SceneDesc wall_scene(bool mirror) {
    SceneDesc d;
    MaterialId red = d.add_material(diffuse_material("red", Vec3(0.8f, 0.1f, 0.1f)));
    ObjectDesc wall;
    wall.shape = ShapeKind::Quad;
    wall.material = red;
    wall.transform = compose_trs(Vec3d(0, 0, 0), Vec3d(90, 0, 0), Vec3d(1.0));
    d.add_object(wall);
    if (mirror) {
        MaterialDesc m;
        m.name = "mirror";
        m.base_color = Vec3(0.9f);
        m.metallic = 1.0f;
        m.roughness = 0.0f;
        ObjectDesc o;
        o.shape = ShapeKind::Quad;
        o.material = d.add_material(m);
        // Behind the camera, facing -Z... the camera looks at it and sees the wall reflected.
        o.transform = compose_trs(Vec3d(0, 0, 8), Vec3d(-90, 0, 0), Vec3d(4.0));
        d.add_object(o);
    }
    return d;
}

Ray ray_to(Vec3 from, Vec3 to) { return Ray{from, glm::normalize(to - from)}; }

}  // namespace

TEST_CASE("AOV: albedo, normal, depth and position of the first surface", "[aov]") {
    Diagnostics diag;
    auto scene = RenderScene::bake(wall_scene(false), {}, diag);
    Sampler s(SamplerKind::Independent, 1);
    s.start(0, 0);
    AovSample a = first_surface(*scene, ray_to({0.2f, 0.1f, 4.0f}, {0.2f, 0.1f, 0.0f}), s);
    REQUIRE(a.hit);
    CHECK(a.depth == Approx(4.0f));
    CHECK(a.albedo.x == Approx(0.8f));
    CHECK(a.albedo.y == Approx(0.1f));
    CHECK(a.normal.z == Approx(1.0f));
    CHECK(a.position.x == Approx(0.2f));
    CHECK(a.position.y == Approx(0.1f));
    // Missed rays: nothing.
    AovSample miss = first_surface(*scene, ray_to({0, 0, 4}, {0, 0, 8}), s);
    CHECK_FALSE(miss.hit);
    CHECK(miss.albedo == Vec3(0.0f));
}

TEST_CASE("AOV: a smooth mirror shows the albedo and normal of what it reflects", "[aov]") {
    Diagnostics diag;
    auto scene = RenderScene::bake(wall_scene(true), {}, diag);
    Sampler s(SamplerKind::Independent, 1);
    s.start(0, 0);
    // From (0,0,4) towards +Z: the mirror at z = 8, then back to the wall at z = 0.
    AovSample a = first_surface(*scene, ray_to({0, 0, 4}, {0, 0, 8}), s);
    REQUIRE(a.hit);
    CHECK(a.depth == Approx(4.0f));  // depth and position stay those of the first hit
    CHECK(a.position.z == Approx(8.0f));
    CHECK(a.albedo.x == Approx(0.8f));
    CHECK(a.albedo.y == Approx(0.1f));
    CHECK(a.normal.z == Approx(1.0f));
}

TEST_CASE("Debug views: depth, front/back faces and BVH cost", "[aov][debug]") {
    Diagnostics diag;
    SceneDesc d = wall_scene(false);
    auto scene = RenderScene::bake(d, {}, diag);
    Sampler s(SamplerKind::Independent, 1);
    s.start(0, 0);
    const Ray front = ray_to({0, 0, 4}, {0, 0, 0}), back = ray_to({0, 0, -4}, {0, 0, 0});
    CHECK(debug_view_color(*scene, DebugView::FrontBack, front, s, 0.001f).y > 0.5f);
    CHECK(debug_view_color(*scene, DebugView::FrontBack, back, s, 0.001f).x > 0.5f);
    // Depth view: 1 / (1 + t / r) with r half the scene's diagonal.
    float r = 0.5f * glm::length(scene->bounds().hi - scene->bounds().lo);
    CHECK(debug_view_color(*scene, DebugView::Depth, front, s, 0.001f).x == Approx(1.0f / (1.0f + 4.0f / r)));
    // Wireframe: a ray at the quad's edge is drawn as a line, one at the centre of a triangle is not.
    Vec3 base = debug_view_color(*scene, DebugView::Wireframe, ray_to({0.5f, -0.3f, 4}, {0.5f, -0.3f, 0}), s, 0.001f);
    Vec3 edge = debug_view_color(*scene, DebugView::Wireframe, ray_to({0.9999f, 0.3f, 4}, {0.9999f, 0.3f, 0}), s, 0.001f);
    CHECK(edge != base);

    // BVH cost: brute force tests every primitive; the BVH tests far fewer on a big scene.
    SceneDesc big;
    ObjectDesc o;
    o.shape = ShapeKind::Mesh;
    o.mesh = big.add_mesh(make_sphere_mesh(1.0f, 64, 128));
    big.add_object(o);
    BakeOptions brute;
    brute.use_bvh = false;
    auto with = RenderScene::bake(big, {}, diag);
    auto without = RenderScene::bake(big, brute, diag);
    Ray r0 = ray_to({0, 0, 5}, {0, 0, 0});
    CHECK(without->traversal_cost(r0) == without->triangle_count());
    CHECK(with->traversal_cost(r0) * 20 < with->triangle_count());
    CHECK(with->traversal_cost(r0) > 0);
    // The heat map is monotone in brightness at its ends.
    CHECK(heat_map(0.0f) == Vec3(0.0f));
    CHECK(heat_map(1.0f) == Vec3(1.0f));
}

TEST_CASE("AOV images of the Cornell box: pixels see walls at plausible depths", "[aov]") {
    SceneDesc d = make_cornell_box();
    Diagnostics diag;
    auto scene = RenderScene::bake(d, {}, diag);
    Camera cam(d.cameras.at(0), 32, 32);
    AovImages a = render_aovs(*scene, cam, 4, 0, 2);
    REQUIRE(a.width == 32);
    size_t covered = 0;
    for (size_t i = 0; i < a.depth.size(); ++i) {
        INFO("pixel " << i);
        if (a.coverage[i] == 0.0f) {
            REQUIRE(a.depth[i] == 0.0f);
            continue;
        }
        ++covered;
        REQUIRE(a.depth[i] > 0.0f);
        REQUIRE(a.depth[i] < 20.0f);
        Vec3 n(a.normal[3 * i], a.normal[3 * i + 1], a.normal[3 * i + 2]);
        REQUIRE(glm::length(n) <= 1.0001f);
        REQUIRE(glm::length(n) > 0.3f * a.coverage[i]);  // misses add zero normals
    }
    CHECK(covered > a.depth.size() * 3 / 4);
    // Deterministic for any thread count.
    AovImages b = render_aovs(*scene, cam, 4, 0, 1);
    REQUIRE(a.albedo == b.albedo);
    REQUIRE(a.depth == b.depth);
}
