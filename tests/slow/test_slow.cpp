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

namespace {
FilmSnapshot render_builtin(const SceneDesc& d, const std::shared_ptr<const RenderScene>& scene, int size,
                            uint64_t spp, uint64_t seed, bool all_effects) {
    RenderSettings rs;
    rs.width = rs.height = size;
    rs.spp = spp;
    rs.seed = seed;
    rs.integrator.all_effects_kernel = all_effects;
    Camera cam(d.cameras.at(0), size, size);
    RenderSession s(scene, cam, rs);
    s.run();
    REQUIRE(s.progress().invalid_samples == 0);
    return s.snapshot();
}
}  // namespace

TEST_CASE("Specialized and all-effects kernels agree statistically on every built-in scene", "[slow][render][kernel]") {
    for (const auto& b : builtin_scenes()) {
        auto d = make_builtin_scene(b.name);
        REQUIRE(d);
        Diagnostics diag;
        auto scene = RenderScene::bake(*d, {}, diag);
        // Blocks of 4x4 pixels: z^2 of the block-mean luminance difference over the variance.
        const int size = 32, blk = 4;
        FilmSnapshot a = render_builtin(*d, scene, size, 64, 1, false);
        FilmSnapshot c = render_builtin(*d, scene, size, 64, 2, true);
        double z2 = 0;
        int n = 0;
        for (int by = 0; by < size; by += blk)
            for (int bx = 0; bx < size; bx += blk) {
                double da = 0, dc = 0, va = 0, vc = 0;
                for (int y = by; y < by + blk; ++y)
                    for (int x = bx; x < bx + blk; ++x) {
                        size_t i = static_cast<size_t>(y * size + x);
                        auto lum = [&](const FilmSnapshot& f) {
                            return 0.2126 * double(f.rgb[3 * i]) + 0.7152 * double(f.rgb[3 * i + 1]) +
                                   0.0722 * double(f.rgb[3 * i + 2]);
                        };
                        da += lum(a);
                        dc += lum(c);
                        va += double(a.variance[i]);
                        vc += double(c.variance[i]);
                    }
                if (va + vc <= 1e-12) continue;
                z2 += (da - dc) * (da - dc) / (va + vc);
                ++n;
            }
        INFO(b.name << ": mean z^2 " << (n ? z2 / n : 0.0) << " over " << n << " blocks");
        if (n > 0) CHECK(z2 / n < 2.0);
    }
}
