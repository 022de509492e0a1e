// The light tree (renderer/lights/light_tree.h): its pmf sums to one and matches what it samples,
// light_pdf agrees with sample_light under both selections, renders agree with the power
// sampler, and degenerate light sets give no NaN.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "engine/mesh_shapes.h"
#include "renderer/scene/render_scene.h"
#include "renderer/session/render_session.h"
#include "renderer/sampling/sampler.h"
#include "chi2.h"

using namespace ptcr;

namespace {

// A floor under `n` small lights of powers spread over two decades: one-sided quads facing
// down (some two-sided, some cosine), spheres, point and spot lights; optionally a sun.
SceneDesc many_lights(int n, uint32_t seed, bool sun, bool omni_only = false) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    SceneDesc s;
    MaterialId fm = s.add_material(diffuse_material("floor", Vec3(0.6f)));
    ObjectDesc f;
    f.shape = ShapeKind::Quad;
    f.material = fm;
    f.transform = scale_matrix({6, 1, 6});
    s.add_object(f);
    for (int i = 0; i < n; ++i) {
        const double px = -5.0 + 10.0 * double(U(rng));
        const double py = 0.4 + 1.6 * double(U(rng));
        const double pz = -5.0 + 10.0 * double(U(rng));
        const Vec3d pos(px, py, pz);
        const float power = std::pow(10.0f, 2.0f * U(rng));
        const Vec3 col(0.4f + 0.6f * U(rng), 0.4f + 0.6f * U(rng), 0.4f + 0.6f * U(rng));
        const int kind = omni_only ? 1 + i % 2 : i % 6;
        if (kind == 2 || kind == 5) {
            LightDesc l;
            l.kind = kind == 2 ? LightDesc::Kind::Point : LightDesc::Kind::Spot;
            l.color = col;
            l.intensity = 0.05f * power;
            l.transform = compose_trs(pos, {-90.0 + 40.0 * double(U(rng)), 0, 0}, {1, 1, 1});  // -Z points down
            s.lights.push_back(l);
            continue;
        }
        MaterialDesc m = diffuse_material("lamp" + std::to_string(i), Vec3(0.0f), col * power, kind == 3);
        m.cosine_emission = kind == 4;
        MaterialId lm = s.add_material(m);
        ObjectDesc o;
        o.material = lm;
        if (kind == 1) {
            o.shape = ShapeKind::Sphere;
            o.transform = compose_trs(pos, {0, 0, 0}, {0.05, 0.05, 0.05});
        } else {
            o.shape = ShapeKind::Quad;
            o.transform = compose_trs(pos, {180.0 + 30.0 * double(U(rng)), 0, 0}, {0.06, 1, 0.06});  // faces down
        }
        s.add_object(o);
    }
    if (sun) {
        s.sun.enabled = true;
        s.sun.elevation_deg = 40.0f;
        s.sun.irradiance = 2.0f;
    }
    CameraDesc cam;
    cam.position = {0, 6, 8};
    cam.target = {0, 0, 0};
    cam.vfov_deg = 50;
    s.add_camera(cam);
    return s;
}

std::shared_ptr<const RenderScene> bake(const SceneDesc& d, LightSelection sel) {
    Diagnostics diag;
    BakeOptions opt;
    opt.light_selection = sel;
    auto sc = RenderScene::bake(d, opt, diag);
    REQUIRE_FALSE(diag.has_errors());
    return sc;
}

Vec3 random_ref(std::mt19937& rng) {
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    return Vec3(-6.0f + 12.0f * U(rng), 3.0f * U(rng), -6.0f + 12.0f * U(rng));
}

}  // namespace

TEST_CASE("Light tree: pmf over all lights sums to one and sampled frequencies match it", "[lights][tree]") {
    // Omni-directional lights only: no node can bound them away, so the pmf sums to one.
    {
        auto sc = bake(many_lights(120, 3, false, true), LightSelection::Tree);
        const LightSampler& ls = sc->light_sampler();
        REQUIRE(ls.tree().node_count() == 2 * sc->lights().size() - 1);
        std::mt19937 rng(11);
        for (int k = 0; k < 20; ++k) {
            Vec3 p = random_ref(rng);
            double sum = 0;
            for (size_t i = 0; i < sc->lights().size(); ++i) sum += double(ls.pmf(i, p));
            INFO("point " << p.x << " " << p.y << " " << p.z);
            CHECK(sum == Approx(1.0).epsilon(1e-4));
        }
    }
    // Mixed lights and a sun: chi-square of the chosen light against the pmf, with the
    // probability that no light is chosen (all bounded away) as one more category.
    auto sc = bake(many_lights(300, 5, true), LightSelection::Tree);
    const LightSampler& ls = sc->light_sampler();
    const size_t nl = sc->lights().size();
    std::mt19937 rng(7);
    IndependentSampler smp(9);
    for (int k = 0; k < 6; ++k) {
        Vec3 p = random_ref(rng);
        std::vector<double> pmf(nl + 1, 0.0), obs(nl + 1, 0.0);
        double sum = 0;
        for (size_t i = 0; i < nl; ++i) {
            pmf[i] = double(ls.pmf(i, p));
            REQUIRE(std::isfinite(pmf[i]));
            REQUIRE(pmf[i] >= 0.0);
            sum += pmf[i];
        }
        REQUIRE(sum <= 1.0 + 1e-4);
        REQUIRE(sum > 0.3);
        pmf[nl] = std::max(0.0, 1.0 - sum);
        const int N = 200000;
        for (int i = 0; i < N; ++i) {
            smp.start(uint32_t(k), uint64_t(i));
            auto c = ls.sample(smp.get1d(), p);
            if (!c) {
                obs[nl] += 1;
                continue;
            }
            REQUIRE(c->light < nl);
            // The returned pmf is the one pmf() recomputes.
            REQUIRE(c->pmf == Approx(pmf[c->light]).epsilon(1e-4));
            obs[c->light] += 1;
        }
        // Pool categories expected to hold fewer than 5 samples.
        double chi2 = 0, pool_e = 0, pool_o = 0;
        int dof = -1;
        for (size_t i = 0; i <= nl; ++i) {
            double e = pmf[i] * N;
            if (e < 5) {
                pool_e += e;
                pool_o += obs[i];
                REQUIRE((e > 0 || obs[i] == 0));  // never sampled where the pmf is zero
                continue;
            }
            chi2 += (obs[i] - e) * (obs[i] - e) / e;
            ++dof;
        }
        if (pool_e >= 5) {
            chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
            ++dof;
        }
        REQUIRE(dof > 10);
        const double pval = test::gamma_q(0.5 * dof, 0.5 * chi2);
        INFO("point " << k << ": chi2 " << chi2 << " dof " << dof << " p " << pval << " pmf sum " << sum);
        CHECK(pval > 1e-4);
    }
}

TEST_CASE("light_pdf equals the pdf of sample_light for the same light point, for both selections", "[lights][tree]") {
    for (LightSelection sel : {LightSelection::Power, LightSelection::Tree}) {
        auto sc = bake(many_lights(200, 8, true), sel);
        const LightSampler& ls = sc->light_sampler();
        std::mt19937 rng(13);
        IndependentSampler smp(21);
        int compared = 0, mismatch = 0;
        for (int k = 0; k < 40; ++k) {
            SurfacePoint ref;
            ref.p = random_ref(rng);
            for (int i = 0; i < 2000; ++i) {
                smp.start(uint32_t(k), uint64_t(i));
                const float uc = smp.get1d();
                auto s = sample_light(*sc, ref, uc, smp.get2d());
                if (!s) continue;
                REQUIRE(std::isfinite(s->pdf));
                REQUIRE(is_finite(s->le));
                REQUIRE(s->pdf > 0.0f);
                auto c = ls.sample(uc, ref.p);
                REQUIRE(c);
                const Light& l = sc->lights()[c->light];
                if (!l.is_area()) continue;  // distant and punctual: checked in test_lights_sampling
                const float lp = light_pdf(*sc, c->light, ref.p, s->point.p, s->point.ng);
                ++compared;
                if (!(std::fabs(lp - s->pdf) <= 1e-3f * s->pdf)) ++mismatch;
            }
        }
        INFO((sel == LightSelection::Tree ? "tree" : "power") << ": " << mismatch << " of " << compared);
        // About half the samples land on lights facing away (one-sided: no sample).
        REQUIRE(compared > 8000);
        CHECK(mismatch <= compared / 8000);
    }
}

TEST_CASE("Renders with the light tree and the power sampler agree statistically", "[lights][tree][render]") {
    const SceneDesc d = many_lights(150, 17, false);
    auto render = [&](LightSelection sel, uint64_t seed) {
        auto sc = bake(d, sel);
        RenderSettings rs;
        rs.width = 24;
        rs.height = 24;
        rs.spp = 192;
        rs.seed = seed;
        rs.integrator.sampler = SamplerKind::Independent;  // z^2 needs independent samples
        Camera cam(d.cameras.at(0), rs.width, rs.height);
        RenderSession session(sc, cam, rs);
        session.run();
        REQUIRE(session.progress().invalid_samples == 0);
        return session.snapshot();
    };
    FilmSnapshot a = render(LightSelection::Tree, 1), b = render(LightSelection::Power, 2);
    double z2 = 0, va = 0, vb = 0;
    int n = 0;
    for (int by = 0; by < 24; by += 2)
        for (int bx = 0; bx < 24; bx += 2) {
            double la = 0, lb = 0, v = 0;
            for (int y = by; y < by + 2; ++y)
                for (int x = bx; x < bx + 2; ++x) {
                    const size_t i = size_t(y) * 24 + size_t(x);
                    la += double(luminance(a.pixel(x, y)));
                    lb += double(luminance(b.pixel(x, y)));
                    v += double(a.variance[i]) + double(b.variance[i]);
                    va += double(a.variance[i]);
                    vb += double(b.variance[i]);
                }
            if (v <= 0) continue;
            z2 += (la - lb) * (la - lb) / v;
            ++n;
        }
    INFO("mean z^2 " << z2 / n << " over " << n << " blocks; summed variance tree " << va << " power " << vb);
    REQUIRE(n > 100);
    CHECK(z2 / n < 1.5);
    CHECK(z2 / n > 0.6);
}

TEST_CASE("Light tree: zero-power, coincident, single and back-facing lights give no NaN", "[lights][tree]") {
    IndependentSampler smp(4);
    auto check_tree = [&](const std::vector<LightBounds>& lights, const Vec3& p, bool expect_some) {
        LightTree t;
        t.build(lights);
        double sum = 0;
        for (uint32_t i = 0; i < lights.size(); ++i) {
            float q = t.pmf(i, p);
            REQUIRE(std::isfinite(q));
            REQUIRE(q >= 0.0f);
            if (!(lights[i].phi > 0.0f)) REQUIRE(q == 0.0f);
            sum += double(q);
        }
        int found = 0;
        for (int i = 0; i < 2000; ++i) {
            smp.start(0, uint64_t(i));
            auto c = t.sample(smp.get1d(), p);
            if (!c) continue;
            ++found;
            REQUIRE(std::isfinite(c->pmf));
            REQUIRE(c->pmf > 0.0f);
            REQUIRE(lights[c->light].phi > 0.0f);
            REQUIRE(c->pmf == Approx(t.pmf(c->light, p)).epsilon(1e-5));
        }
        if (expect_some) {
            CHECK(sum == Approx(1.0).epsilon(1e-5));
            CHECK(found == 2000);
        } else {
            CHECK(sum == 0.0);
            CHECK(found == 0);
        }
    };
    auto point = [](Vec3 p, float phi) {
        LightBounds b;
        b.box.grow(p);
        b.phi = phi;
        b.cos_o = -1.0f;
        b.cos_e = 0.0f;
        return b;
    };
    auto facing_down = [](Vec3 c, float phi) {  // a small one-sided square facing -y
        LightBounds b;
        b.box.grow(c - Vec3(0.1f, 0.0f, 0.1f));
        b.box.grow(c + Vec3(0.1f, 0.0f, 0.1f));
        b.phi = phi;
        b.w = Vec3(0, -1, 0);
        b.cos_o = 1.0f;
        b.cos_e = 0.0f;
        return b;
    };
    // Zero power only: nothing to choose.
    check_tree({point(Vec3(0), 0.0f), point(Vec3(1), 0.0f)}, Vec3(0, 2, 0), false);
    // Zero power among others.
    check_tree({point(Vec3(0), 0.0f), point(Vec3(1), 2.0f), point(Vec3(2), 0.0f), point(Vec3(3), 1.0f)},
               Vec3(0, 2, 0), true);
    // A single light, seen from its own position and from far away.
    check_tree({point(Vec3(1, 2, 3), 5.0f)}, Vec3(1, 2, 3), true);
    check_tree({point(Vec3(1, 2, 3), 5.0f)}, Vec3(1e6f, 0, 0), true);
    // Many coincident lights, seen from where they are and from beside them.
    std::vector<LightBounds> same(100, point(Vec3(0.5f), 1.0f));
    check_tree(same, Vec3(0.5f), true);
    check_tree(same, Vec3(0.5f, 3.0f, 0.5f), true);
    // One-sided lights behind the point: all bounded away; in front: found.
    std::vector<LightBounds> above;
    for (int i = 0; i < 50; ++i) above.push_back(facing_down(Vec3(float(i % 7), 2.0f, float(i / 7)), 1.0f + float(i)));
    check_tree(above, Vec3(3, 5, 3), false);
    check_tree(above, Vec3(3, 0, 3), true);
    // Absurd powers stay finite.
    check_tree({point(Vec3(0), 1e30f), point(Vec3(0, 1, 0), 1e-30f), point(Vec3(5), 3e38f)}, Vec3(0, 0.5f, 0), true);

    // Through a whole scene: lights behind a point above all of them, and a single light.
    for (int n : {1, 40}) {
        SceneDesc d = many_lights(n, 2, false);
        auto sc = bake(d, LightSelection::Tree);
        for (Vec3 p : {Vec3(0, 10, 0), Vec3(0, 0.01f, 0), Vec3(0, -1, 0)}) {
            SurfacePoint ref;
            ref.p = p;
            for (int i = 0; i < 500; ++i) {
                smp.start(1, uint64_t(i));
                auto s = sample_light(*sc, ref, smp.get1d(), smp.get2d());
                if (!s) continue;
                REQUIRE(std::isfinite(s->pdf));
                REQUIRE(s->pdf > 0.0f);
                REQUIRE(is_finite(s->le));
            }
        }
    }
}
