// Every sampling routine against its pdf: chi-square fits, pdf integrals, sample/pdf agreement.
#include <catch2/catch.hpp>

#include "chi2.h"
#include "engine/mesh_shapes.h"
#include "renderer/lights/lights.h"
#include "renderer/materials/material.h"
#include "renderer/scene/render_scene.h"
#include "renderer/sampling/sampler.h"
#include "renderer/sampling/sampling.h"
#include "test_util.h"

using namespace ptcr;

TEST_CASE("chi2 harness rejects a wrong sampler", "[chi2]") {
    // The cosine sampler tested against the uniform-hemisphere pdf must fail: the test can fail.
    IndependentSampler s(1);
    test::Chi2Options o;
    auto r = test::chi2_test(
        [&](int i) { s.start(0, static_cast<uint64_t>(i)); return std::optional<Vec3>(sample_cosine_hemisphere(s.get2d())); },
        [](const Vec3& w) { return w.z > 0 ? 1.0 / (2 * M_PI) : 0.0; }, o);
    INFO(r.message);
    REQUIRE_FALSE(r.passed);
}

TEST_CASE("Cosine hemisphere and diffuse BSDF sampling match their pdf", "[chi2][sampling]") {
    const Vec3 normals[] = {Vec3(0, 0, 1), glm::normalize(Vec3(1, 1, 0.2f)), Vec3(0, -1, 0)};
    const float wo_z[] = {1.0f, 0.5f, 0.01f};  // includes grazing incidence
    const int tests = 9;
    for (const Vec3& n : normals)
        for (float woz : wo_z) {
            Frame f = Frame::from_z(n);
            Vec3 wo = f.from_local(glm::normalize(Vec3(std::sqrt(1 - woz * woz), 0, woz)));
            Bsdf bsdf(DiffuseBsdf{Vec3(0.7f)}, n, n, wo, true);
            IndependentSampler s(5);
            test::Chi2Options o;
            o.num_tests = tests;
            auto r = test::chi2_test(
                [&](int i) -> std::optional<Vec3> {
                    s.start(1, static_cast<uint64_t>(i));
                    auto bs = bsdf.sample(wo, s.get2d(), 0.5f);
                    if (!bs) return std::nullopt;
                    // eval and pdf agree with what sample returned
                    REQUIRE(bs->pdf == Approx(bsdf.pdf(wo, bs->wi)).epsilon(1e-4));
                    REQUIRE(bs->f.x == Approx(bsdf.eval(wo, bs->wi).x).epsilon(1e-5));
                    return bs->wi;
                },
                [&](const Vec3& w) { return double(bsdf.pdf(wo, w)); }, o);
            INFO(r.message);
            CHECK(r.pdf_integral == Approx(1.0).epsilon(0.01));
            REQUIRE(r.passed);
        }
}

TEST_CASE("Diffuse BSDF is reciprocal and energy conserving", "[sampling]") {
    test::Rng rng(3);
    Vec3 n(0, 0, 1);
    for (int i = 0; i < 1000; ++i) {
        Vec3 a = rng.unit_vector(), b = rng.unit_vector();
        a.z = std::fabs(a.z); b.z = std::fabs(b.z);
        Bsdf ba(DiffuseBsdf{Vec3(0.9f)}, n, n, a, true);
        Bsdf bb(DiffuseBsdf{Vec3(0.9f)}, n, n, b, true);
        REQUIRE(ba.eval(a, b) == bb.eval(b, a));
    }
    // Albedo: integral of f cos over the hemisphere equals the albedo.
    Bsdf bsdf(DiffuseBsdf{Vec3(0.9f)}, n, n, n, true);
    IndependentSampler s(9);
    double sum = 0;
    const int N = 200000;
    for (int i = 0; i < N; ++i) {
        s.start(0, static_cast<uint64_t>(i));
        auto bs = bsdf.sample(n, s.get2d(), 0.5f);
        REQUIRE(bs);
        sum += double(bs->f.x * bsdf.abs_cos(bs->wi) / bs->pdf);
    }
    CHECK(sum / N == Approx(0.9).epsilon(1e-4));
}

namespace {

// A scene that holds one emitter, seen from `ref`: tests light sampling against light_pdf.
struct LightFixture {
    std::shared_ptr<const RenderScene> scene;
    explicit LightFixture(ObjectDesc emitter) {
        SceneDesc s;
        // Two-sided: a one-sided light returns no sample for points behind it (zero radiance),
        // which would change the density tested here.
        MaterialId m = s.add_material(diffuse_material("light", Vec3(0.5f), Vec3(1.0f, 2.0f, 3.0f), true));
        emitter.material = m;
        if (emitter.shape == ShapeKind::Mesh) emitter.mesh = s.add_mesh(make_quad_from_corners({-1, 1, -1}, {1, 1, -1}, {0.5f, 2, 1}, {-1, 1.5f, 1}));
        s.add_object(emitter);
        Diagnostics d;
        BakeOptions opt;
        opt.rebase = false;  // the reference points are in world space
        scene = RenderScene::bake(s, opt, d);
    }
    // Density of sample_light producing direction w from ref (0 if w misses the light). Area
    // sampling may also pick points hidden behind the light's own front side (their shadow
    // rays are blocked, which keeps the estimator unbiased): along w, the density is then the
    // sum over every crossing of the light. Cone sampling only produces the visible side.
    bool all_crossings = false;
    double pdf(const SurfacePoint& ref, const Vec3& w) const {
        double sum = 0.0;
        Ray r = spawn_ray(ref, w);
        for (int k = 0; k < 4; ++k) {
            auto h = scene->intersect(r);
            if (!h || h->info.light < 0) break;
            sum += double(light_pdf(*scene, static_cast<uint32_t>(h->info.light), ref.p, h->sp.p, h->sp.ng));
            if (!all_crossings) break;
            r = spawn_ray(h->sp, w);
        }
        return sum;
    }
};

}  // namespace

TEST_CASE("Light sampling matches light_pdf for triangles, spheres and ellipsoids", "[chi2][sampling][lights]") {
    ObjectDesc quad;  // a skewed quad (two triangles)
    quad.shape = ShapeKind::Mesh;
    ObjectDesc round;
    round.shape = ShapeKind::Sphere;
    round.transform = compose_trs({0.3, 2.5, 0.2}, {10, 20, 30}, Vec3d(0.8));
    ObjectDesc small_round = round;  // subtends a tiny angle: the Taylor branch
    small_round.transform = compose_trs({0.3, 60.0, 0.2}, {0, 0, 0}, Vec3d(0.8));
    ObjectDesc ellipsoid;
    ellipsoid.shape = ShapeKind::Sphere;
    // Seen from inside: area sampling from outside has an infinite (integrable) density at the
    // silhouette that a binned test cannot integrate reliably.
    ellipsoid.transform = compose_trs({0.2, 0.1, 0.05}, {30, 0, 45}, {1.5, 0.4, 0.8});
    ObjectDesc around;  // reference point inside a sphere light: area sampling
    around.shape = ShapeKind::Sphere;
    around.transform = compose_trs({0.2, 0.1, 0.0}, {0, 0, 0}, Vec3d(3.0));
    const ObjectDesc cases[] = {quad, round, small_round, ellipsoid, around};
    const char* names[] = {"quad", "round sphere", "distant sphere", "ellipsoid", "inside sphere"};
    for (int c = 0; c < 5; ++c) {
        LightFixture fx(cases[c]);
        REQUIRE(fx.scene->lights().size() >= 1);
        SurfacePoint ref;
        ref.p = Vec3(0.0f);
        ref.error = Vec3(0.0f);
        ref.ng = Vec3(0, 1, 0);
        IndependentSampler s(21);
        test::Chi2Options o;
        o.num_tests = 5;
        o.samples = 300000;
        o.substeps = 32;
        // The lights' silhouettes cut cells: integrate the pdf finely.
        if (c == 2) {  // zoom in on the 0.76-degree cone
            o.axis = glm::normalize(Vec3(0.3f, 60.0f, 0.2f));
            o.z_min = std::cos(0.9 * M_PI / 180);
        }
        int fails = 0;
        auto r = test::chi2_test(
            [&](int i) -> std::optional<Vec3> {
                s.start(2, static_cast<uint64_t>(i));
                float uc = s.get1d();
                auto ls = sample_light(*fx.scene, ref, uc, s.get2d());
                if (!ls) { ++fails; return std::nullopt; }
                return ls->wi;
            },
            [&](const Vec3& w) { return fx.pdf(ref, w); }, o);
        INFO(names[c] << ": " << r.message << " integral " << r.pdf_integral);
        REQUIRE(r.passed);
        CHECK(r.pdf_integral == Approx(1.0).epsilon(0.02));
        CHECK(fails < 10);
    }
}

TEST_CASE("Uniform triangle and sphere warps are uniform", "[sampling]") {
    IndependentSampler s(4);
    // Triangle: mean barycentric is 1/3 each, and all in range.
    double m0 = 0, m1 = 0;
    const int N = 200000;
    for (int i = 0; i < N; ++i) {
        s.start(0, static_cast<uint64_t>(i));
        Vec2 b = sample_uniform_triangle(s.get2d());
        REQUIRE(b.x >= 0); REQUIRE(b.y >= 0); REQUIRE(b.x + b.y <= 1.0f + 1e-6f);
        m0 += double(b.x); m1 += double(b.y);
    }
    CHECK(m0 / N == Approx(1.0 / 3).epsilon(0.01));
    CHECK(m1 / N == Approx(1.0 / 3).epsilon(0.01));
    test::Chi2Options o;
    auto r = test::chi2_test(
        [&](int i) { s.start(1, static_cast<uint64_t>(i)); return std::optional<Vec3>(sample_uniform_sphere(s.get2d())); },
        [](const Vec3&) { return 1.0 / (4 * M_PI); }, o);
    INFO(r.message);
    REQUIRE(r.passed);
}

TEST_CASE("Distribution1D samples proportionally and skips zero weights", "[sampling]") {
    Distribution1D d({0.0, 1.0, 0.0, 3.0, 0.0});
    std::vector<int> counts(5, 0);
    IndependentSampler s(8);
    const int N = 400000;
    for (int i = 0; i < N; ++i) {
        s.start(0, static_cast<uint64_t>(i));
        ++counts[d.sample(s.get1d())];
    }
    REQUIRE(counts[0] == 0);
    REQUIRE(counts[2] == 0);
    REQUIRE(counts[4] == 0);
    CHECK(counts[1] / double(N) == Approx(0.25).epsilon(0.01));
    CHECK(d.pmf(3) == Approx(0.75f));
    REQUIRE(d.sample(0.0f) == 1);
    REQUIRE(d.sample(0.99999994f) == 3);
    Distribution1D empty({0.0, 0.0});
    REQUIRE(empty.empty());
}

TEST_CASE("Sampler values are keyed by pixel, sample and dimension only", "[sampling]") {
    IndependentSampler a(123), b(123);
    a.start(10, 5, 0);
    float a0 = a.get1d(), a1 = a.get1d(), a2 = a.get1d();
    b.start(10, 5, 2);
    REQUIRE(b.get1d() == a2);
    b.start(10, 5, 1);
    REQUIRE(b.get1d() == a1);
    b.start(10, 5);
    REQUIRE(b.get1d() == a0);
    b.start(11, 5);
    REQUIRE(b.get1d() != a0);
    IndependentSampler c(124);
    c.start(10, 5);
    REQUIRE(c.get1d() != a0);
    // Values stay in [0, 1).
    for (int i = 0; i < 100000; ++i) {
        a.start(static_cast<uint64_t>(i), 0);
        float v = a.get1d();
        REQUIRE(v >= 0.0f);
        REQUIRE(v < 1.0f);
    }
}
