// Slow suite (ctest label "slow"; PTCR_SLOW_TESTS=1 scripts/test.sh runs it): the default
// suite's properties at sizes that take minutes.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include "engine/builtin_scenes.h"
#include "engine/mesh_shapes.h"
#include "renderer/scene/render_scene.h"
#include "renderer/session/render_session.h"
#include "../render_util.h"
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
        for (bool rebase : {false, true}) {  // world coordinates as they are, and render space
            Diagnostics d;
            BakeOptions opt;
            opt.rebase = rebase;
            auto scene = RenderScene::bake(s, opt, d);
            test::Rng rng(5);
            int misses = 0;
            for (int i = 0; i < 1000000; ++i) {
                Vec3 local = rng.unit_vector() * (0.75f * std::cbrt(rng.uniform()));
                const Vec3d world = Vec3d(offset) + double(scale) * Vec3d(local);
                if (!scene->intersect({scene->to_render(world), rng.unit_vector()})) ++misses;
            }
            INFO("scale " << scale << " rebase " << rebase);
            REQUIRE(misses == 0);
        }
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
        rs.integrator.sampler = SamplerKind::Independent;  // z^2 needs a calibrated variance estimate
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
    rs.integrator.sampler = SamplerKind::Independent;  // z^2 needs a calibrated variance estimate
    return test::render_film(scene, d.cameras.at(0), rs);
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
        int n = 0, exact = 0;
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
                if (va + vc <= 1e-12) {
                    // A noiseless block (the furnace's exact answer): both kernels give it.
                    CHECK(std::fabs(da - dc) <= 1e-4 * (1.0 + std::fabs(da)));
                    ++exact;
                    continue;
                }
                z2 += (da - dc) * (da - dc) / (va + vc);
                ++n;
            }
        INFO(b.name << ": mean z^2 " << (n ? z2 / n : 0.0) << " over " << n << " blocks, " << exact << " noiseless");
        REQUIRE(n + exact == (size / blk) * (size / blk));  // every block compared one way or the other
        if (n > 0) CHECK(z2 / n < 2.0);
    }
}

TEST_CASE("No NaN or Inf in 10^7 samples of hard cases", "[slow][robustness]") {
    // Lights inside fog and touching surfaces, a delta sun and a 30-degree sun, and a scene at
    // 1e-4 and at 1e4 scale: 2 x 10^6 camera samples each.
    auto base = [](double scale) {
        SceneDesc s;
        MaterialId white = s.add_material(diffuse_material("white", Vec3(0.7f)));
        MaterialId lamp = s.add_material(diffuse_material("lamp", Vec3(0.5f), Vec3(20.0f), true));
        ObjectDesc floor;
        floor.shape = ShapeKind::Quad;
        floor.material = white;
        floor.transform = scale_matrix(Vec3d(4.0 * scale));
        s.add_object(floor);
        ObjectDesc ball;
        ball.shape = ShapeKind::Sphere;
        ball.material = lamp;  // an emitter resting on the floor: it touches the surface
        ball.transform = compose_trs(Vec3d(0, 0.3, 0) * scale, {0, 0, 0}, Vec3d(0.3 * scale));
        s.add_object(ball);
        CameraDesc c;
        c.position = Vec3d(0, 1.5, 3) * scale;
        c.target = Vec3d(0, 0.3, 0) * scale;
        s.add_camera(c);
        return s;
    };
    std::vector<std::pair<std::string, SceneDesc>> cases;
    {
        SceneDesc s = base(1.0);
        s.fog.enabled = true;
        s.fog.medium.sigma_s = Vec3(0.8f);
        s.fog.medium.sigma_a = Vec3(0.1f, 0.0f, 0.3f);
        s.fog.medium.g = 0.95f;
        cases.emplace_back("light in fog, touching the floor", s);
    }
    for (float diameter : {0.0f, 30.0f}) {
        SceneDesc s = base(1.0);
        s.background.kind = BackgroundDesc::Kind::Sky;
        s.background.color = Vec3(1.0f);
        s.sun.enabled = true;
        s.sun.elevation_deg = 20.0f;
        s.sun.angular_diameter_deg = diameter;
        cases.emplace_back("sun of " + std::to_string(diameter) + " degrees", s);
    }
    cases.emplace_back("scale 1e-4", base(1e-4));
    cases.emplace_back("scale 1e4", base(1e4));
    for (auto& [name, s] : cases) {
        Diagnostics d;
        auto scene = RenderScene::bake(s, {}, d);
        RenderSettings rs;
        rs.width = rs.height = 64;
        rs.spp = 500;  // 64 x 64 x 500 = 2.05 M samples
        Camera cam(s.cameras[0], 64, 64);
        RenderSession session(scene, cam, rs);
        session.run();
        INFO(name);
        CHECK(session.progress().invalid_samples == 0);
        CHECK(session.progress().pixel_samples == 64u * 64u * 500u);
    }
}
