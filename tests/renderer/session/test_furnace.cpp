// Furnaces: analytic scenes whose every pixel has a known value (white and grey furnaces,
// emitting spheres, smooth and rough glass under a white world).
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/builtin_scenes.h"
#include "engine/mesh_shapes.h"
#include "render_util.h"

using namespace ptcr;

using test::render;

TEST_CASE("White furnace: albedo 1 under a uniform environment of 1 renders exactly 1", "[render][furnace]") {
    for (SamplerKind k : {SamplerKind::Independent, SamplerKind::Sobol}) {
        FilmSnapshot s = render(make_furnace_scene(1.0f), 32, 32, 16, 0, {}, 0, 64, k);
        REQUIRE(s.min_spp == 16);
        for (size_t i = 0; i < s.rgb.size(); ++i) REQUIRE(std::fabs(s.rgb[i] - 1.0f) < 1e-5f);
    }
}

TEST_CASE("Inside an emitting sphere of albedo 0.5 and emission 0.5 the radiance is 1, for every sampler", "[render][furnace][sobol]") {
    // pbrt-v4's integrator test: L = Le + albedo L, so L = 0.5 / (1 - 0.5) = 1 everywhere. It
    // exercises NEE towards the sphere from inside, MIS, Russian roulette and unbounded depth.
    for (bool analytic : {true, false}) {
        SceneDesc d;
        MaterialId m = d.add_material(diffuse_material("glow", Vec3(0.5f), Vec3(0.5f), true));
        ObjectDesc o;
        o.material = m;
        if (analytic) {
            o.shape = ShapeKind::Sphere;
        } else {
            o.shape = ShapeKind::Mesh;
            MeshDesc mesh = make_sphere_mesh(1.0f, 24, 48);
            mesh.normals.clear();  // flat facets: shading normals would not conserve energy exactly
            o.mesh = d.add_mesh(std::move(mesh));
        }
        d.add_object(o);
        CameraDesc c;
        c.position = {0.1, -0.2, 0.05};
        c.target = {1, 0.3, 0.2};
        c.vfov_deg = 90;
        d.add_camera(c);
        for (SamplerKind k : {SamplerKind::Independent, SamplerKind::Sobol}) {
            SceneDesc dd = d;
            FilmSnapshot s = render(dd, 16, 16, 256, 0, {}, 1, 64, k);
            double sum = 0;
            for (float v : s.rgb) sum += static_cast<double>(v);
            double mean = sum / static_cast<double>(s.rgb.size());
            INFO((analytic ? "analytic" : "mesh") << " sphere, sampler " << static_cast<int>(k) << ": mean " << mean);
            CHECK(mean == Approx(1.0).epsilon(0.01));
        }
    }
}

TEST_CASE("Furnace through --background: albedo 0.5 gives 0.5 on the sphere", "[render][furnace]") {
    SceneDesc desc = make_furnace_scene(0.5f);
    desc.background.color = Vec3(0.0f);  // the override below must supply the environment
    BakeOptions bake;
    bake.background_override = Vec3(1.0f);
    const int W = 48;
    FilmSnapshot s = render(desc, W, W, 64, 0, bake);
    // Pixels whose whole footprint is on the sphere: within the disc of the sphere's image.
    // Sphere radius 1 at distance 4, vfov 30: angular radius asin(1/4) = 14.48 deg.
    double sum = 0, sum_var = 0;
    int n = 0;
    const double tan_half = std::tan(15.0 * M_PI / 180), r_img = std::tan(std::asin(0.25));
    for (int y = 0; y < W; ++y)
        for (int x = 0; x < W; ++x) {
            double sx = ((x + 0.5) / W * 2 - 1) * tan_half, sy = ((y + 0.5) / W * 2 - 1) * tan_half;
            double r = std::sqrt(sx * sx + sy * sy);
            if (r < 0.9 * r_img) {
                sum += double(s.pixel(x, y).x);
                sum_var += double(s.variance[static_cast<size_t>(y) * W + x]);
                ++n;
            } else if (r > 1.1 * r_img) {
                REQUIRE(s.pixel(x, y).x == 1.0f);  // background seen directly
            }
        }
    REQUIRE(n > 200);
    double mean = sum / n, sigma = std::sqrt(sum_var) / n;
    INFO("mean " << mean << " sigma " << sigma);
    CHECK(std::fabs(mean - 0.5) < 4 * sigma + 1e-4);
    CHECK(sigma < 0.01);
}

TEST_CASE("Furnace: a smooth glass sphere under a uniform environment renders 1", "[render][furnace]") {
    SceneDesc desc = make_furnace_scene(1.0f);
    MaterialDesc glass;
    glass.name = "glass";
    glass.base_color = Vec3(1.0f);
    glass.transmission = 1.0f;
    glass.thickness = 1.0f;  // a volume: refraction in and out
    glass.roughness = 0.0f;
    glass.ior = 1.5f;
    desc.materials[0] = glass;
    FilmSnapshot s = render(desc, 32, 32, 64);
    double sum = 0;
    for (float v : s.rgb) sum += double(v);
    double mean = sum / double(s.rgb.size());
    INFO("mean " << mean);
    // Every path ends in the environment with weight exactly 1 (R + T = 1 at each interface,
    // radiance scaling cancels on exit); Russian roulette only adds noise.
    CHECK(mean == Approx(1.0).epsilon(0.01));
    for (float v : s.rgb) CHECK(v < 1.5f);
}

TEST_CASE("Furnace: rough glass spheres, thick and thin, render 0.97..1 at every roughness", "[render][furnace]") {
    // The case: a glass sphere under a white world, 256 bounces, no roulette. Before
    // the multiple-scattering lobes the centre kept 0.14 (thin) and 0.38 (thick) at roughness 1.
    for (bool thin : {true, false})
        for (float r : {0.25f, 0.5f, 0.75f, 1.0f}) {
            SceneDesc desc = make_furnace_scene(1.0f);
            MaterialDesc glass;
            glass.name = "glass";
            glass.base_color = Vec3(1.0f);
            glass.transmission = 1.0f;
            glass.thickness = thin ? 0.0f : 1.0f;
            glass.roughness = r;
            glass.ior = 1.5f;
            desc.materials[0] = glass;
            RenderSettings rs;
            rs.width = rs.height = 16;
            rs.spp = 128;
            rs.integrator.max_bounces = 256;
            rs.integrator.roulette_depth = -1;
            FilmSnapshot s = test::render_film(test::bake_clean(desc), desc.cameras.at(0), rs);
            double sum = 0;
            int n = 0;
            for (int y = 5; y < 11; ++y)
                for (int x = 5; x < 11; ++x, ++n) sum += double(luminance(s.pixel(x, y)));
            INFO((thin ? "thin" : "thick") << " roughness " << r << " centre " << sum / n);
            CHECK(sum / n >= 0.97);
            CHECK(sum / n <= 1.03);
        }
}
