// Slow suite (ctest label "slow"; PTCR_SLOW_TESTS=1 scripts/test.sh runs it): the default
// suite's properties at sizes that take minutes.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include "engine/builtin_scenes.h"
#include "engine/mesh_shapes.h"
#include "renderer/render_scene.h"
#include "renderer/render_session.h"
#include "../test_util.h"

using namespace ptcr;

TEST_CASE("Watertightness with 10^6 rays per placement", "[slow][watertight]") {
    MeshDesc mesh = make_sphere_mesh(1.0f, 64, 128, 0.2f, 9);
    const std::pair<float, Vec3> placements[] = {{1.0f, Vec3(0.0f)}, {1e-4f, Vec3(0.0f)}, {1e4f, Vec3(0.0f)},
                                                 {1.0f, Vec3(1e4f, -1e4f, 1e4f)}};
    for (const auto& [scale, offset] : placements) {
        SceneDesc s;
        ObjectDesc o;
        o.mesh = s.add_mesh(mesh);
        o.transform = translation_matrix(Vec3d(offset)) * scale_matrix(Vec3d(scale));
        s.add_object(o);
        Diagnostics d;
        auto scene = RenderScene::bake(s, {}, d);
        test::Rng rng(5);
        int misses = 0;
        for (int i = 0; i < 1000000; ++i) {
            Vec3 local = rng.unit_vector() * (0.75f * std::cbrt(rng.uniform()));
            if (!scene->intersect({offset + scale * local, rng.unit_vector()})) ++misses;
        }
        INFO("scale " << scale);
        REQUIRE(misses == 0);
    }
}

TEST_CASE("Cornell box at 4096 spp has no invalid samples and agrees with an independent render", "[slow][render]") {
    SceneDesc desc = make_cornell_box();
    Diagnostics d;
    auto scene = RenderScene::bake(desc, {}, d);
    auto render = [&](uint64_t seed, uint64_t spp) {
        RenderSettings rs;
        rs.width = rs.height = 48;
        rs.spp = spp;
        rs.seed = seed;
        RenderSession s(scene, Camera(desc.cameras[0], 48, 48), rs);
        s.run();
        REQUIRE(s.progress().invalid_samples == 0);
        return s.snapshot();
    };
    FilmSnapshot a = render(1, 4096), b = render(2, 1024);
    double z2 = 0;
    int n = 0;
    for (size_t i = 0; i < a.variance.size(); ++i) {
        double la = 0.2126 * double(a.rgb[3 * i]) + 0.7152 * double(a.rgb[3 * i + 1]) + 0.0722 * double(a.rgb[3 * i + 2]);
        double lb = 0.2126 * double(b.rgb[3 * i]) + 0.7152 * double(b.rgb[3 * i + 1]) + 0.0722 * double(b.rgb[3 * i + 2]);
        double v = double(a.variance[i]) + double(b.variance[i]);
        if (v <= 0) continue;
        z2 += (la - lb) * (la - lb) / v;
        ++n;
    }
    INFO("mean z^2 " << z2 / n);
    CHECK(z2 / n > 0.8);
    CHECK(z2 / n < 1.25);
}
