// Sampling of the distant lights against their pdfs: the sun cone, an environment map and the
// baked sky (chi-square), sample pdf == evaluated pdf (the one MIS uses), and the light
// sampler's pdf for environment + sun through sample_light.
#include <catch2/catch.hpp>

#include <cmath>

#include "chi2.h"
#include "renderer/sampling/distribution2d.h"
#include "renderer/lights/environment.h"
#include "renderer/scene/render_scene.h"
#include "renderer/sampling/sampler.h"
#include "renderer/lights/sky.h"
#include "renderer/lights/sun.h"
#include "test_util.h"

using namespace ptcr;

namespace {

// A non-uniform procedural map: a hot spot, a gradient, a dark band and a black region.
EnvironmentMap procedural_map(int w, int h, float rotation = 0.0f) {
    std::vector<Vec3> t(size_t(w) * size_t(h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float u = (x + 0.5f) / w, v = (y + 0.5f) / h;
            Vec3 c(0.2f + u, 0.5f * (1 - v), 0.3f);
            if (y > h * 3 / 4 && x < w / 3) c = Vec3(0.0f);  // black: never sampled
            if (x >= w / 2 && x < w / 2 + 2 && y >= h / 4 && y < h / 4 + 2) c = Vec3(200.0f, 150.0f, 100.0f);
            if (y == h / 2) c *= 0.01f;
            t[size_t(y) * size_t(w) + size_t(x)] = c;
        }
    return EnvironmentMap(std::move(t), w, h, Vec3(1.0f), rotation);
}

test::Chi2Result chi2_env(const EnvironmentMap& env, uint64_t seed, test::Chi2Options o) {
    IndependentSampler s(seed);
    return test::chi2_test(
        [&](int i) -> std::optional<Vec3> {
            s.start(0, static_cast<uint64_t>(i));
            auto es = env.sample(s.get2d());
            if (!es) return std::nullopt;
            return es->wi;
        },
        [&](const Vec3& w) { return double(env.pdf(w)); }, o);
}

}  // namespace

TEST_CASE("PiecewiseConstant1D and Distribution2D sample their density", "[lights][sampling]") {
    std::vector<float> f = {1, 0, 3, 0, 0, 4};
    PiecewiseConstant1D d(f.data(), f.size());
    CHECK(d.integral() == Approx(8.0 / 6.0));
    IndependentSampler s(3);
    std::vector<int> counts(6, 0);
    const int N = 200000;
    for (int i = 0; i < N; ++i) {
        s.start(0, uint64_t(i));
        float pdf = 0;
        size_t cell = 0;
        float x = d.sample(s.get1d(), &pdf, &cell);
        REQUIRE(x >= 0.0f);
        REQUIRE(x < 1.0f);
        REQUIRE(cell == size_t(x * 6));
        REQUIRE(pdf == Approx(d.pdf(x)));
        ++counts[cell];
    }
    CHECK(counts[1] == 0);
    CHECK(counts[3] + counts[4] == 0);
    CHECK(counts[2] / double(N) == Approx(3.0 / 8).epsilon(0.02));
    CHECK(counts[5] / double(N) == Approx(4.0 / 8).epsilon(0.02));
    // 2D: the pdf integrates to 1 and the sampled pdf equals pdf().
    std::vector<float> g = {0, 1, 2, 3, 4, 0, 0, 1};
    Distribution2D d2(g, 4, 2);
    double integral = 0;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) integral += double(d2.pdf({(x + 0.5f) / 4, (y + 0.5f) / 2})) / 8.0;
    CHECK(integral == Approx(1.0));
    for (int i = 0; i < 1000; ++i) {
        s.start(1, uint64_t(i));
        float pdf = 0;
        Vec2 uv = d2.sample(s.get2d(), &pdf);
        REQUIRE(pdf > 0.0f);
        REQUIRE(pdf == Approx(d2.pdf(uv)));
    }
    Distribution2D zero(std::vector<float>(8, 0.0f), 4, 2);
    CHECK(zero.empty());
}

TEST_CASE("Environment map convention: u = 0.5 faces +X, u = 0.25 faces -Z, row 0 is the zenith", "[lights]") {
    Vec2 c = EnvironmentMap::dir_to_uv({1, 0, 0});
    CHECK(c.x == Approx(0.5f));
    CHECK(c.y == Approx(0.5f));
    CHECK(EnvironmentMap::dir_to_uv({0, 0, -1}).x == Approx(0.25f));
    CHECK(EnvironmentMap::dir_to_uv({0, 0, 1}).x == Approx(0.75f));
    CHECK(EnvironmentMap::dir_to_uv({0, 1, 0}).y == Approx(0.0f).margin(1e-6));
    test::Rng rng(5);
    for (int i = 0; i < 1000; ++i) {
        Vec3 d = rng.unit_vector();
        Vec3 back = EnvironmentMap::uv_to_dir(EnvironmentMap::dir_to_uv(d));
        REQUIRE(glm::length(back - d) < 1e-4f);
    }
    // Rotation by 90 degrees about +Y brings what the map has at +X to world -Z.
    std::vector<Vec3> t(64 * 32, Vec3(0.0f));
    for (int y = 12; y < 20; ++y)
        for (int x = 30; x < 34; ++x) t[size_t(y) * 64 + size_t(x)] = Vec3(1.0f);  // around +X
    EnvironmentMap plain(t, 64, 32, Vec3(1.0f), 0.0f), rot(t, 64, 32, Vec3(1.0f), 90.0f);
    CHECK(plain.eval({1, 0, 0}).x == Approx(1.0f));
    CHECK(rot.eval({1, 0, 0}).x == Approx(0.0f));
    CHECK(rot.eval({0, 0, -1}).x == Approx(1.0f));
}

TEST_CASE("Environment map sampling matches its pdf (chi-square, rotated, non-uniform map)", "[chi2][lights]") {
    // 33.75 degrees = 3 texels: the texel edges stay on the grid's cell edges, so the harness
    // integrates the piecewise-constant pdf exactly (other angles: see the next test case).
    const float rotations[] = {0.0f, 33.75f};
    for (float rot : rotations) {
        EnvironmentMap env = procedural_map(32, 16, rot);
        test::Chi2Options o;
        o.num_tests = 3;
        o.samples = 400000;
        o.substeps = 16;
        o.axis = Vec3(0, 1, 0);  // rings of the grid follow the map's rows
        auto r = chi2_env(env, 11 + uint64_t(rot), o);
        INFO("rotation " << rot << ": " << r.message << " integral " << r.pdf_integral);
        REQUIRE(r.passed);
        CHECK(r.pdf_integral == Approx(1.0).epsilon(0.02));
    }
    // Zoomed on the hot spot (most of the probability): the cells resolve its texels.
    EnvironmentMap env = procedural_map(32, 16);
    test::Chi2Options o;
    o.num_tests = 3;
    o.samples = 400000;
    o.substeps = 16;
    o.axis = EnvironmentMap::uv_to_dir({17.0f / 32, 5.0f / 16});
    o.z_min = std::cos(0.5);
    auto r = chi2_env(env, 99, o);
    INFO(r.message << " integral " << r.pdf_integral);
    REQUIRE(r.passed);
}

TEST_CASE("Environment map: sampled pdf equals pdf(), le equals eval(), estimator is unbiased", "[lights]") {
    EnvironmentMap env = procedural_map(32, 16, 20.0f);
    IndependentSampler s(7);
    Vec3 sum(0.0f);
    const int N = 200000;
    int mismatch = 0, dark = 0;
    for (int i = 0; i < N; ++i) {
        s.start(0, uint64_t(i));
        auto es = env.sample(s.get2d());
        REQUIRE(es);
        REQUIRE(std::isfinite(es->pdf));
        // The direction maps back into the sampled cell except within rounding of its edges.
        if (std::fabs(es->pdf - env.pdf(es->wi)) > 1e-3f * es->pdf) ++mismatch;
        REQUIRE(glm::length(es->le - env.eval(es->wi)) <= 1e-3f * (1.0f + max_component(es->le)));
        // A black texel next to a lit one is sampled where its interpolant fades to zero.
        if (!(max_component(es->le) > 0.0f)) ++dark;
        sum += es->le / es->pdf;
    }
    CHECK(mismatch < N / 2000);
    CHECK(dark < N / 200);
    // E[L / pdf] = integral of L over the sphere = 4 pi mean radiance.
    Vec3 est = sum / float(N), exact = env.mean_radiance() * (4.0f * kPi);
    for (int c = 0; c < 3; ++c) CHECK(est[c] == Approx(exact[c]).epsilon(0.01));
}

TEST_CASE("Sun cone sampling matches its pdf (chi-square): 30 degrees and the real 0.53", "[chi2][lights]") {
    const Vec3 dir = glm::normalize(Vec3(0.3f, 0.8f, -0.5f));
    {  // A large disk through the shared harness.
        SunLight sun(dir, Vec3(3.0f), glm::radians(30.0));
        IndependentSampler s(13);
        test::Chi2Options o;
        o.samples = 300000;
        o.substeps = 32;
        o.axis = dir;
        o.z_min = std::cos(glm::radians(18.0));
        o.theta_res = 10;
        o.phi_res = 16;
        auto r = test::chi2_test(
            [&](int i) -> std::optional<Vec3> {
                s.start(0, uint64_t(i));
                DistantSample ds = sun.sample(s.get2d());
                REQUIRE(ds.pdf == sun.pdf(ds.wi));
                return ds.wi;
            },
            [&](const Vec3& w) { return double(sun.pdf(w)); }, o);
        INFO(r.message << " integral " << r.pdf_integral);
        REQUIRE(r.passed);
        CHECK(r.pdf_integral == Approx(1.0).epsilon(0.02));
    }
    // The real sun (0.265 degrees half-angle) is below what a float dot product resolves, so
    // its samples are binned here in double precision: uniform in (sin^2 theta, phi).
    const double half = glm::radians(0.265);
    SunLight sun(dir, Vec3(3.0f), 2.0 * half);
    double sm = std::sin(half);
    CHECK(double(sun.radiance().x) * M_PI * sm * sm == Approx(3.0).epsilon(1e-4));
    const Frame f = Frame::from_z(dir);
    const int nt = 10, np = 8, N = 200000;
    std::vector<double> counts(nt * np, 0.0);
    IndependentSampler s(14);
    for (int i = 0; i < N; ++i) {
        s.start(0, uint64_t(i));
        DistantSample ds = sun.sample(s.get2d());
        REQUIRE(ds.pdf == sun.pdf(ds.wi));
        REQUIRE(ds.pdf == Approx(1.0 / (2 * M_PI * (1 - std::cos(half)))).epsilon(1e-3));
        Vec3d w(ds.wi), a(dir);
        double sin_t = glm::length(glm::cross(w, a));
        REQUIRE(sin_t <= sm * (1 + 1e-3));
        double phi = std::atan2(double(glm::dot(ds.wi, f.y)), double(glm::dot(ds.wi, f.x))) + M_PI;
        int ti = std::min(nt - 1, int(sin_t * sin_t / (sm * sm) * nt));
        int pi = std::min(np - 1, int(phi / (2 * M_PI) * np));
        counts[size_t(ti * np + pi)] += 1;
    }
    double chi2 = 0, e = double(N) / (nt * np);
    for (double c : counts) chi2 += (c - e) * (c - e) / e;
    double p = test::gamma_q((nt * np - 1) / 2.0, chi2 / 2.0);
    INFO("small sun chi2 " << chi2 << " p " << p);
    CHECK(p > 0.005);
}

TEST_CASE("Sky sampling matches its pdf (chi-square) at noon and dawn", "[chi2][lights][sky]") {
    const float elevations[] = {60.0f, 2.0f};
    for (float el : elevations) {
        BackgroundDesc bg;
        bg.kind = BackgroundDesc::Kind::Sky;
        bg.color = Vec3(1.0f);
        SunDesc sun;
        sun.enabled = true;
        sun.elevation_deg = el;
        sun.azimuth_deg = 30.0f;
        EnvironmentMap sky = bake_sky(bg, sun, 128, 64);
        test::Chi2Options o;
        o.num_tests = 2;
        o.samples = 300000;
        o.substeps = 16;
        o.axis = Vec3(0, 1, 0);
        auto r = chi2_env(sky, 17, o);
        INFO("elevation " << el << ": " << r.message << " integral " << r.pdf_integral);
        REQUIRE(r.passed);
        CHECK(r.pdf_integral == Approx(1.0).epsilon(0.02));
        IndependentSampler s(1);
        for (int i = 0; i < 20000; ++i) {
            s.start(1, uint64_t(i));
            auto es = sky.sample(s.get2d());
            REQUIRE(es);
            REQUIRE(es->pdf == Approx(sky.pdf(es->wi)).epsilon(1e-3));
        }
    }
}

TEST_CASE("Sky looks like daylight: blue at noon, red at the horizon at dawn, sun dims when low", "[lights][sky]") {
    SkyModel m(3.0f);
    Vec3 noon_sun(0, 1, 0);
    Vec3 zen = m.radiance({0, 1, 0}, glm::normalize(Vec3(0.3f, 0.9f, 0)));
    INFO("zenith " << zen.x << " " << zen.y << " " << zen.z);
    CHECK(zen.z > zen.y);
    CHECK(zen.y > zen.x);
    Vec3 dawn_sun = glm::normalize(Vec3(1, 0.03f, 0));
    Vec3 hor = m.radiance(glm::normalize(Vec3(1, 0.05f, 0.1f)), dawn_sun);
    INFO("dawn horizon " << hor.x << " " << hor.y << " " << hor.z);
    CHECK(hor.x > 1.5f * hor.z);
    Vec3 t_noon = m.sun_transmittance(noon_sun), t_dawn = m.sun_transmittance(dawn_sun);
    CHECK(t_noon.x > 0.7f);
    CHECK(t_noon.z > 0.5f);
    CHECK(t_dawn.z < 0.05f * t_noon.z);  // the low sun is red: blue is scattered away
    CHECK(t_dawn.x > 4.0f * t_dawn.z);
    CHECK(m.sun_transmittance(glm::normalize(Vec3(1, -0.1f, 0))) == Vec3(0.0f));
    // More turbidity: a dimmer sun.
    CHECK(SkyModel(8.0f).sun_transmittance(noon_sun).y < t_noon.y);
}

namespace {
struct DistantFixture {
    std::shared_ptr<const RenderScene> scene;
    explicit DistantFixture(float sun_diam) {
        SceneDesc d;
        ObjectDesc o;
        o.shape = ShapeKind::Sphere;
        d.add_object(o);
        d.background.kind = BackgroundDesc::Kind::Sky;
        d.background.color = Vec3(1.0f);
        d.sun.enabled = true;
        d.sun.elevation_deg = 35.0f;
        d.sun.angular_diameter_deg = sun_diam;
        Diagnostics diag;
        scene = RenderScene::bake(d, {}, diag);
    }
};
}  // namespace

TEST_CASE("sample_light over sky + sun: pdf equals the pmf-weighted pdf MIS uses; no NaN", "[lights]") {
    const float diameters[] = {0.53f, 30.0f, 0.0f};
    for (float diam : diameters) {
        DistantFixture fx(diam);
        const RenderScene& sc = *fx.scene;
        REQUIRE(sc.lighting().env_light >= 0);
        REQUIRE(sc.lighting().sun_light >= 0);
        REQUIRE(sc.effects().has(Effect::Sky));
        REQUIRE(sc.effects().has(Effect::Sun));
        const LightSampler& ls = sc.light_sampler();
        SurfacePoint ref;
        ref.p = Vec3(0, 3, 0);
        IndependentSampler s(5);
        int sun_hits = 0, n_delta = 0, mismatch = 0;
        const int N = diam == 30.0f ? 1000000 : 100000;
        for (int i = 0; i < N; ++i) {
            s.start(0, uint64_t(i));
            float uc = s.get1d();
            auto smp = sample_light(sc, ref, uc, s.get2d());
            REQUIRE(smp);
            REQUIRE(is_finite(smp->le));
            REQUIRE(std::isfinite(smp->pdf));
            REQUIRE(smp->pdf > 0.0f);
            size_t li = ls.sample(uc, ref.p)->light;
            if (smp->delta) {
                ++n_delta;
                REQUIRE(smp->pdf == ls.pmf(li, ref.p));
                continue;
            }
            float expect = li == size_t(sc.lighting().sun_light)
                               ? ls.pmf(li, ref.p) * sc.lighting().sun->pdf(smp->wi)
                               : ls.pmf(li, ref.p) * sc.lighting().env->pdf(smp->wi);
            // Equal except within rounding of a table cell's edge.
            if (std::fabs(smp->pdf - expect) > 1e-3f * expect) ++mismatch;
            if (li == size_t(sc.lighting().sun_light)) ++sun_hits;
        }
        CHECK(mismatch < N / 1000);
        CHECK((diam == 0.0f ? n_delta : sun_hits) > 0);
    }
}
