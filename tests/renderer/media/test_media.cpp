// Participating media: the Henyey-Greenstein phase function and free-flight sampling against
// their densities, and whole-path estimates in analytic scenes (transmittance through fog and
// interiors, furnaces, an analog random walk, NEE against phase sampling alone, robustness).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "chi2.h"
#include "engine/mesh_shapes.h"
#include "renderer/integrator/integrator.h"
#include "renderer/media/medium.h"
#include "renderer/media/phase.h"
#include "renderer/scene/render_scene.h"
#include "renderer/sampling/sampler.h"
#include "renderer/sampling/sampling.h"
#include "test_util.h"

using namespace ptcr;

namespace {

/// Mean and variance of the mean, per channel, of li() along one ray.
struct Estimate {
    Vec3d mean{0.0}, var{0.0};
    uint64_t invalid = 0;
};

Estimate estimate(const RenderScene& scene, const Ray& ray, int n, int max_bounces, uint64_t seed,
                  uint64_t pixel = 0, LightStrategy strategy = LightStrategy::Mis) {
    IntegratorSettings is;
    is.max_bounces = max_bounces;
    is.light_strategy = strategy;
    PathIntegrator integ(scene, is);
    Sampler s(SamplerKind::Independent, seed);
    TraceCounters tc;
    Vec3d sum(0.0), sum2(0.0);
    Estimate e;
    for (int i = 0; i < n; ++i) {
        s.start(pixel, static_cast<uint64_t>(i), PathIntegrator::kFirstDimension);
        Vec3 L = integ.li(ray, s, tc);
        if (!is_finite(L)) {
            ++e.invalid;
            continue;
        }
        sum += Vec3d(L);
        sum2 += Vec3d(L) * Vec3d(L);
    }
    e.mean = sum / double(n);
    e.var = glm::max(sum2 / double(n) - e.mean * e.mean, Vec3d(0.0)) / double(n);
    return e;
}

std::shared_ptr<const RenderScene> bake(const SceneDesc& d) {
    Diagnostics diag;
    auto s = RenderScene::bake(d, {}, diag);
    REQUIRE_FALSE(diag.has_errors());
    return s;
}

/// A closed, index-matched (ior 1, smooth) volumetric material: its surface is invisible and
/// only its interior medium acts.
MaterialDesc index_matched(Vec3 sigma_s, Vec3 att_color = Vec3(1.0f), float att_dist = kInfinity,
                           float g = 0.0f) {
    MaterialDesc m;
    m.name = "index-matched";
    m.base_color = Vec3(1.0f);
    m.transmission = 1.0f;
    m.thickness = 1.0f;
    m.roughness = 0.0f;
    m.ior = 1.0f;
    m.attenuation_color = att_color;
    m.attenuation_distance = att_dist;
    m.interior_scattering = sigma_s;
    m.interior_g = g;
    return m;
}

/// An emitting quad of radiance `le` at z = z0 facing +z (towards a camera on +z).
void add_emitter(SceneDesc& s, Vec3 le, double z0) {
    MaterialDesc lamp = diffuse_material("lamp", Vec3(0.0f), le);
    ObjectDesc o;
    o.shape = ShapeKind::Quad;
    o.material = s.add_material(lamp);
    o.transform = compose_trs({0, 0, z0}, {90, 0, 0}, {50, 1, 50});
    s.add_object(o);
}

void check_close(const Estimate& e, const Vec3d& expect, double k = 4.5, double abs_tol = 1e-6) {
    for (int c = 0; c < 3; ++c) {
        INFO("channel " << c << ": " << e.mean[c] << " expected " << expect[c] << " sigma "
                        << std::sqrt(e.var[c]));
        CHECK(std::fabs(e.mean[c] - expect[c]) <= k * std::sqrt(e.var[c]) + abs_tol);
    }
}

}  // namespace

TEST_CASE("Henyey-Greenstein sampling matches its pdf (chi-square) and integrates to 1", "[chi2][media]") {
    const float gs[] = {-0.7f, 0.0f, 0.3f, 0.9f};
    const Vec3 dirs[] = {Vec3(0, 0, 1), glm::normalize(Vec3(0.3f, -1.0f, 0.2f))};
    for (float g : gs)
        for (const Vec3& dir : dirs) {
            IndependentSampler s(7);
            test::Chi2Options o;
            o.num_tests = 8;
            o.axis = dir;  // the lobe is around the travel direction
            if (g >= 0.9f) o.z_min = 0.0;  // zoom on the narrow forward peak
            auto r = test::chi2_test(
                [&](int i) -> std::optional<Vec3> {
                    s.start(3, static_cast<uint64_t>(i));
                    return sample_hg(g, dir, s.get2d());
                },
                [&](const Vec3& w) { return double(hg_phase(g, glm::dot(dir, w))); }, o);
            INFO("g " << g << ": " << r.message);
            CHECK(r.pdf_integral == Approx(1.0).epsilon(0.01));
            CHECK(r.passed);
        }
}

TEST_CASE("Henyey-Greenstein: mean cosine is g (forward for g > 0), sphere integral is 1", "[media]") {
    for (float g : {-0.99f, -0.7f, 0.0f, 0.3f, 0.9f, 0.99f}) {
        // Integral over the sphere with a fine quadrature in cos theta (the peak needs it).
        double integral = 0.0, mean_cos = 0.0;
        const int n = 200000;
        for (int i = 0; i < n; ++i) {
            double c = -1.0 + (i + 0.5) * 2.0 / n;
            double p = double(hg_phase(g, float(c))) * 2.0 * M_PI * 2.0 / n;
            integral += p;
            mean_cos += p * c;
        }
        INFO("g " << g);
        CHECK(integral == Approx(1.0).epsilon(2e-3));
        CHECK(mean_cos == Approx(double(g)).margin(3e-3));
        // Sampled cosines average g too (a sign error in the inversion would give -g).
        IndependentSampler s(11);
        double sc = 0.0;
        const int m = 200000;
        for (int i = 0; i < m; ++i) {
            s.start(0, static_cast<uint64_t>(i));
            sc += double(sample_hg_cos(g, s.get1d()));
        }
        CHECK(sc / m == Approx(double(g)).margin(0.01));
    }
}

TEST_CASE("Free-flight sampling: distances follow the channel-mixture pdf (chi-square)", "[chi2][media]") {
    // A chromatic medium with one channel that neither absorbs nor scatters.
    HomogeneousMedium m = HomogeneousMedium::make(Vec3(0.5f, 0.0f, 0.0f), Vec3(1.0f, 2.0f, 0.0f), 0.0f);
    const Vec3 betas[] = {Vec3(1.0f), Vec3(0.2f, 1.0f, 3.0f), Vec3(1.0f, 0.0f, 0.0f)};
    const float t_max = 1.5f;
    for (const Vec3& beta : betas) {
        Vec3 p = beta / (beta.x + beta.y + beta.z);
        const int bins = 40, n = 400000;
        std::vector<double> obs(bins + 1, 0.0), expct(bins + 1, 0.0);
        IndependentSampler s(5);
        for (int i = 0; i < n; ++i) {
            s.start(1, static_cast<uint64_t>(i));
            float u0 = s.get1d();
            MediumSample ms = m.sample(t_max, beta, u0, s.get1d());
            REQUIRE(is_finite(ms.weight));
            int b = ms.scattered ? std::min(bins - 1, static_cast<int>(ms.t / t_max * bins)) : bins;
            obs[static_cast<size_t>(b)] += 1.0;
        }
        for (int b = 0; b <= bins; ++b) {
            double e = 0.0;
            for (int c = 0; c < 3; ++c) {
                double st = m.sigma_t[c];
                const double pc = p[c], tm = t_max;
                if (b == bins) e += pc * std::exp(-st * tm);
                else e += pc * (std::exp(-st * tm * b / bins) - std::exp(-st * tm * (b + 1) / bins));
            }
            expct[static_cast<size_t>(b)] = e * n;
        }
        double chi2 = 0.0;
        int dof = -1;
        for (int b = 0; b <= bins; ++b)
            if (expct[static_cast<size_t>(b)] > 5.0) {
                double d = obs[static_cast<size_t>(b)] - expct[static_cast<size_t>(b)];
                chi2 += d * d / expct[static_cast<size_t>(b)];
                ++dof;
            }
        double pval = test::gamma_q(dof / 2.0, chi2 / 2.0);
        INFO("beta " << beta.x << "," << beta.y << "," << beta.z << " chi2 " << chi2 << " dof " << dof << " p " << pval);
        CHECK(pval > 0.01 / 3);
    }
}

TEST_CASE("Free-flight weights are unbiased per channel, also with sigma_t = 0 and t_max = inf", "[media]") {
    HomogeneousMedium m = HomogeneousMedium::make(Vec3(0.5f, 0.0f, 0.0f), Vec3(1.0f, 2.0f, 0.0f), 0.3f);
    for (float t_max : {0.7f, kInfinity})
        for (const Vec3& beta : {Vec3(1.0f), Vec3(0.1f, 2.0f, 0.5f)}) {
            IndependentSampler s(9);
            const int n = 400000;
            Vec3d surf(0.0), scat(0.0), surf2(0.0), scat2(0.0);
            for (int i = 0; i < n; ++i) {
                s.start(2, static_cast<uint64_t>(i));
                float u0 = s.get1d();
                MediumSample ms = m.sample(t_max, beta, u0, s.get1d());
                REQUIRE(is_finite(ms.weight));
                Vec3d w(ms.weight);
                if (ms.scattered) { scat += w; scat2 += w * w; }
                else { surf += w; surf2 += w * w; }
            }
            for (int c = 0; c < 3; ++c) {
                double st = m.sigma_t[c], ss = m.sigma_s[c];
                double tr = st > 0 ? std::exp(-st * double(t_max)) : 1.0;
                // E[weight; no event] = Tr(t_max); E[weight; event] = int_0^t_max sigma_s Tr dt.
                double e_surf = tr, e_scat = st > 0 ? ss / st * (1.0 - tr) : 0.0;
                double m_surf = surf[c] / n, m_scat = scat[c] / n;
                double sd_surf = std::sqrt(std::max(0.0, surf2[c] / n - m_surf * m_surf) / n);
                double sd_scat = std::sqrt(std::max(0.0, scat2[c] / n - m_scat * m_scat) / n);
                INFO("t_max " << t_max << " channel " << c << ": surface " << m_surf << " vs " << e_surf
                              << ", scattering " << m_scat << " vs " << e_scat);
                CHECK(std::fabs(m_surf - e_surf) <= 4.5 * sd_surf + 1e-9);
                CHECK(std::fabs(m_scat - e_scat) <= 4.5 * sd_scat + 1e-9);
            }
        }
}

TEST_CASE("Medium stack: entering and leaving closed objects, nesting and overlap", "[media]") {
    MediumStack st(7);  // 7 = the fog
    CHECK(st.current() == 7);
    st.cross(1, 10, true);   // into water (material 1)
    CHECK(st.current() == 10);
    st.cross(2, -1, true);   // into clear glass inside the water
    CHECK(st.current() == -1);
    CHECK(st.after(2, -1, false) == 10);
    st.cross(2, -1, false);  // out of the glass: back in the water
    CHECK(st.current() == 10);
    st.cross(3, 11, true);   // overlapping object of material 3 ...
    st.cross(1, 10, false);  // ... leaving the water first
    CHECK(st.current() == 11);
    st.cross(3, 11, false);
    CHECK(st.current() == 7);
    st.cross(5, 12, false);  // leaving something never entered: unchanged
    CHECK(st.current() == 7);
}

TEST_CASE("Transmittance: an emitter seen through fog and through an absorbing interior", "[media][render]") {
    // Radiance 1 at z = 0 seen from z = 2: exp(-sigma_t * 2) per channel.
    const Vec3 sigma_a(0.5f, 1.0f, 0.0f), sigma_s(0.3f, 0.2f, 0.0f);
    const Ray ray{{0.1f, -0.2f, 2.0f}, {0.0f, 0.0f, -1.0f}};
    for (bool scattering : {false, true}) {
        SceneDesc s;
        add_emitter(s, Vec3(1.0f), 0.0);
        s.fog.enabled = true;
        s.fog.medium.sigma_a = sigma_a;
        s.fog.medium.sigma_s = scattering ? sigma_s : Vec3(0.0f);
        auto scene = bake(s);
        CHECK(scene->has_media());
        CHECK(scene->effects().has(Effect::Media));
        // Max bounces 0: only the directly transmitted light, which is exp(-sigma_t d) whether
        // or not scattering events are sampled on the way.
        Estimate e = estimate(*scene, ray, scattering ? 40000 : 16, 0, 1);
        CHECK(e.invalid == 0);
        const Vec3 st = sigma_a + (scattering ? sigma_s : Vec3(0.0f));
        Vec3d expect = glm::exp(-2.0 * Vec3d(st));
        INFO((scattering ? "scattering" : "absorbing") << " fog");
        if (!scattering)  // deterministic
            for (int c = 0; c < 3; ++c) CHECK(e.mean[c] == Approx(expect[c]).epsilon(1e-5));
        check_close(e, expect);
    }
    // An index-matched box of thickness 1 (z in [0.5, 1.5]) with KHR_materials_volume
    // absorption: attenuation colour c at distance 1 transmits exactly c.
    SceneDesc s;
    add_emitter(s, Vec3(1.0f), 0.0);
    ObjectDesc box;
    box.shape = ShapeKind::Box;
    box.material = s.add_material(index_matched(Vec3(0.0f), Vec3(0.2f, 0.6f, 1.0f), 1.0f));
    box.transform = compose_trs({0, 0, 1.0}, {0, 0, 0}, {3, 3, 0.5});
    s.add_object(box);
    auto scene = bake(s);
    Estimate e = estimate(*scene, ray, 16, 4, 1);
    CHECK(e.mean.x == Approx(0.2).epsilon(1e-4));
    CHECK(e.mean.y == Approx(0.6).epsilon(1e-4));
    CHECK(e.mean.z == Approx(1.0).epsilon(1e-4));
}

TEST_CASE("Furnace: a non-absorbing scattering interior under a white environment renders 1", "[media][render][furnace]") {
    // Chromatic sigma_s (each channel has albedo 1): the channel-mixture weights are not 1 per
    // event, only their expectations are.
    for (float g : {-0.6f, 0.0f, 0.85f}) {
        SceneDesc s;
        ObjectDesc sph;
        sph.shape = ShapeKind::Sphere;
        sph.material = s.add_material(index_matched(Vec3(0.5f, 1.5f, 4.0f), Vec3(1.0f), kInfinity, g));
        s.add_object(sph);
        s.background.color = Vec3(1.0f);
        auto scene = bake(s);
        const Ray rays[] = {{{0, 0, 3}, {0, 0, -1}}, {{0.7f, 0.3f, 3}, {0, 0, -1}}, {{0, 0, 0}, {0, 1, 0}}};
        for (const Ray& r : rays) {
            Estimate e = estimate(*scene, r, 20000, 100000, 3);
            INFO("g " << g << " ray from " << r.o.x << "," << r.o.y << "," << r.o.z);
            CHECK(e.invalid == 0);
            check_close(e, Vec3d(1.0), 4.5, 2e-3);
        }
    }
}

TEST_CASE("Absorbing, scattering sphere agrees with an analog random walk", "[media][render]") {
    // Albedo 0.5, g 0.6, optical radius 2: the renderer's weighted estimator against an analog
    // walk (absorption by roulette, escape scores 1), written independently here.
    const float sigma_t = 2.0f, albedo = 0.5f, g = 0.6f;
    SceneDesc s;
    ObjectDesc sph;
    sph.shape = ShapeKind::Sphere;
    sph.material = s.add_material(index_matched(Vec3(albedo * sigma_t), Vec3(std::exp(-(1 - albedo) * sigma_t)), 1.0f, g));
    s.add_object(sph);
    s.background.color = Vec3(1.0f);
    auto scene = bake(s);
    const Ray ray{{0.3f, 0.0f, 3.0f}, {0.0f, 0.0f, -1.0f}};
    Estimate e = estimate(*scene, ray, 200000, 100000, 4);
    CHECK(e.invalid == 0);

    test::Rng rng(99);
    const int n = 200000;
    double hits = 0.0;
    for (int i = 0; i < n; ++i) {
        Vec3d p(0.3, 0.0, std::sqrt(1.0 - 0.09)), d(0, 0, -1);
        for (;;) {
            // Distance to the sphere's boundary from inside: t^2 + 2 (p.d) t + |p|^2 - 1 = 0.
            double b = glm::dot(p, d), c = glm::dot(p, p) - 1.0;
            double exit = -b + std::sqrt(std::max(0.0, b * b - c));
            double t = -std::log(1.0 - double(rng.uniform())) / double(sigma_t);
            if (t >= exit) { hits += 1.0; break; }
            p += d * t;
            if (rng.uniform() >= albedo) break;
            Vec2 u(rng.uniform(), rng.uniform());
            d = Vec3d(sample_hg(g, Vec3(d), u));
        }
    }
    double ref = hits / n, ref_var = ref * (1 - ref) / n;
    for (int c = 0; c < 3; ++c) {
        INFO("channel " << c << ": renderer " << e.mean[c] << " +- " << std::sqrt(e.var[c]) << ", analog " << ref << " +- " << std::sqrt(ref_var));
        CHECK(std::fabs(e.mean[c] - ref) < 4.5 * std::sqrt(e.var[c] + ref_var));
    }
}

TEST_CASE("Fog with an area light: light sampling with MIS agrees with phase sampling alone", "[media][render]") {
    // The same lamp rendered with light sampling (MIS) and with phase and BSDF sampling alone:
    // NEE from scattering points and surfaces must give the same mean.
    // Config 0: global chromatic fog. Config 1: no fog, but a bounded fog (an index-matched box
    // with a scattering, absorbing interior) that shadow rays and paths cross.
    for (int cfg = 0; cfg < 2; ++cfg) {
        auto make = [cfg] {
            SceneDesc s;
            MaterialId floor = s.add_material(diffuse_material("floor", Vec3(0.6f)));
            ObjectDesc f;
            f.shape = ShapeKind::Quad;
            f.material = floor;
            f.transform = scale_matrix({3, 1, 3});
            s.add_object(f);
            MaterialDesc lamp = diffuse_material("lamp", Vec3(0.0f), Vec3(3.0f, 2.5f, 2.0f));
            ObjectDesc l;
            l.shape = ShapeKind::Quad;
            l.material = s.add_material(lamp);
            l.transform = compose_trs({0.2, 1.2, 0}, {180, 0, 15}, {1.5, 1, 1.5});  // faces down
            s.add_object(l);
            if (cfg == 0) {
                s.fog.enabled = true;
                s.fog.medium.sigma_s = Vec3(0.3f, 0.5f, 0.8f);
                s.fog.medium.sigma_a = Vec3(0.1f, 0.0f, 0.05f);
                s.fog.medium.g = 0.4f;
            } else {
                ObjectDesc box;
                box.shape = ShapeKind::Box;
                box.material = s.add_material(index_matched(Vec3(0.6f, 0.9f, 1.2f), Vec3(0.8f, 0.9f, 1.0f), 1.0f, -0.3f));
                box.transform = compose_trs({0.3, 0.525, 0.2}, {0, 20, 0}, {1.2, 0.475, 1.0});
                s.add_object(box);
            }
            return s;
        };
        auto lit = bake(make());
        REQUIRE_FALSE(lit->lights().empty());
        CHECK(lit->has_index_matched() == (cfg == 1));
        test::Rng rng(5);
        double z2 = 0.0;
        int n = 0;
        for (int r = 0; r < 24; ++r) {
            // Rays from a camera position into the fog, towards the floor and the lamp.
            Vec3 target(rng.uniform(-1.5f, 1.5f), rng.uniform(0.0f, 1.0f), rng.uniform(-1.5f, 1.5f));
            Vec3 o(0.0f, 0.8f, 3.0f);
            Ray ray{o, glm::normalize(target - o)};
            Estimate a = estimate(*lit, ray, 4000, 16, 1, static_cast<uint64_t>(r));
            Estimate b = estimate(*lit, ray, 16000, 16, 2, static_cast<uint64_t>(r), LightStrategy::BsdfOnly);
            CHECK(a.invalid + b.invalid == 0);
            for (int c = 0; c < 3; ++c) {
                double v = a.var[c] + b.var[c];
                if (v <= 0) continue;
                z2 += (a.mean[c] - b.mean[c]) * (a.mean[c] - b.mean[c]) / v;
                ++n;
            }
        }
        INFO("config " << cfg << ": mean z^2 " << z2 / n << " over " << n);
        REQUIRE(n > 50);
        CHECK(z2 / n < 1.6);
        CHECK(z2 / n > 0.5);
    }
}

TEST_CASE("Furnace: refracting glass with a non-absorbing scattering interior renders 1", "[media][render][furnace]") {
    // A real (IOR 1.5) boundary: paths refract in and out, the medium stack follows them, and
    // R + T = 1 at each interface keeps the furnace at 1.
    SceneDesc s;
    MaterialDesc glass = index_matched(Vec3(2.0f, 1.0f, 0.5f), Vec3(1.0f), kInfinity, 0.5f);
    glass.ior = 1.5f;
    ObjectDesc sph;
    sph.shape = ShapeKind::Sphere;
    sph.material = s.add_material(glass);
    s.add_object(sph);
    s.background.color = Vec3(1.0f);
    auto scene = bake(s);
    CHECK_FALSE(scene->has_index_matched());
    for (const Ray& r : {Ray{{0, 0, 3}, {0, 0, -1}}, Ray{{0.8f, 0.1f, 3}, {0, 0, -1}}}) {
        Estimate e = estimate(*scene, r, 20000, 100000, 6);
        CHECK(e.invalid == 0);
        check_close(e, Vec3d(1.0), 4.5, 2e-3);
    }
}

TEST_CASE("Media: no NaN or Inf in extreme configurations", "[media][render]") {
    struct Config {
        const char* name;
        Vec3 fog_a, fog_s;
        float fog_g;
        Vec3 int_s;  // interior of a sphere (index-matched, or glass)
        float int_g;
        bool glass;
    };
    const Config configs[] = {
        {"light inside fog", Vec3(0.1f), Vec3(0.5f), 0.0f, Vec3(0.0f), 0.0f, false},
        {"g = +0.99", Vec3(0.0f), Vec3(1.0f), 0.99f, Vec3(2.0f), 0.99f, true},
        {"g = -0.99", Vec3(0.0f), Vec3(1.0f), -0.99f, Vec3(2.0f), -0.99f, true},
        {"sigma_t in one channel", Vec3(0.0f), Vec3(0.0f, 0.0f, 1.0f), 0.3f, Vec3(0.0f, 3.0f, 0.0f), 0.0f, false},
        {"huge sigma", Vec3(1e6f), Vec3(1e6f), 0.5f, Vec3(1e6f), 0.0f, true},
        {"tiny sigma", Vec3(1e-8f), Vec3(1e-8f), 0.5f, Vec3(1e-8f), 0.0f, false},
        {"absorbing only", Vec3(3.0f, 0.0f, 1.0f), Vec3(0.0f), 0.0f, Vec3(0.0f), 0.0f, true},
    };
    for (const Config& cfg : configs) {
        SceneDesc s;
        MaterialId floor = s.add_material(diffuse_material("floor", Vec3(0.5f)));
        ObjectDesc f;
        f.shape = ShapeKind::Quad;
        f.material = floor;
        f.transform = scale_matrix({4, 1, 4});
        s.add_object(f);
        // A lamp inside the fog, and a second one touching the sphere's boundary.
        ObjectDesc lamp;
        lamp.shape = ShapeKind::Sphere;
        lamp.material = s.add_material(diffuse_material("lamp", Vec3(0.0f), Vec3(5.0f), true));
        lamp.transform = compose_trs({0.8, 1.0, 0.0}, {0, 0, 0}, Vec3d(0.2));
        s.add_object(lamp);
        ObjectDesc panel;
        panel.shape = ShapeKind::Quad;
        panel.material = lamp.material;
        panel.transform = compose_trs({-0.5, 1.0, 0.0}, {180, 0, 0}, {0.3, 1, 0.3});
        s.add_object(panel);
        MaterialDesc im = index_matched(cfg.int_s, Vec3(0.7f), 1.0f, cfg.int_g);
        if (cfg.glass) im.ior = 1.5f;
        ObjectDesc sph;
        sph.shape = ShapeKind::Sphere;
        sph.material = s.add_material(im);
        sph.transform = compose_trs({-0.5, 0.5, 0.0}, {0, 0, 0}, Vec3d(0.5));
        s.add_object(sph);
        s.fog.enabled = true;
        s.fog.medium.sigma_a = cfg.fog_a;
        s.fog.medium.sigma_s = cfg.fog_s;
        s.fog.medium.g = cfg.fog_g;
        s.background.color = Vec3(0.2f);
        auto scene = bake(s);
        test::Rng rng(17);
        uint64_t invalid = 0;
        for (int r = 0; r < 64; ++r) {
            Vec3 o(rng.uniform(-1, 1), rng.uniform(0.1f, 1.5f), rng.uniform(-1, 2));
            Ray ray{o, rng.unit_vector()};
            Estimate e = estimate(*scene, ray, 200, 64, 1, static_cast<uint64_t>(r));
            invalid += e.invalid;
            CHECK(is_finite(Vec3(e.mean)));
        }
        INFO(cfg.name);
        CHECK(invalid == 0);
    }
}

TEST_CASE("Scenes without media bake no media and the integrator skips them", "[media]") {
    SceneDesc s;
    add_emitter(s, Vec3(1.0f), 0.0);
    MaterialDesc glass = index_matched(Vec3(0.0f));  // clear glass: no interior medium
    ObjectDesc sph;
    sph.shape = ShapeKind::Sphere;
    sph.material = s.add_material(glass);
    s.add_object(sph);
    s.fog.enabled = false;
    s.fog.medium.sigma_s = Vec3(1.0f);  // ignored: the fog is off
    auto scene = bake(s);
    CHECK_FALSE(scene->has_media());
    CHECK_FALSE(scene->effects().has(Effect::Media));
    CHECK(scene->fog_medium() == -1);
    // Fog on with zero coefficients is vacuum too.
    s.fog.enabled = true;
    s.fog.medium.sigma_s = Vec3(0.0f);
    CHECK_FALSE(bake(s)->has_media());
    // Bad coefficients are clamped with a warning, never a crash.
    s.fog.medium.sigma_s = Vec3(-1.0f, std::nanf(""), 2.0f);
    s.fog.medium.g = 3.0f;
    Diagnostics d;
    auto bad = RenderScene::bake(s, {}, d);
    CHECK_FALSE(d.all().empty());
    REQUIRE(bad->has_media());
    CHECK(bad->medium(bad->fog_medium()).sigma_s == Vec3(0.0f, 0.0f, 2.0f));
    CHECK(bad->medium(bad->fog_medium()).g < 1.0f);
}

TEST_CASE("Power heuristic stays finite for huge pdfs (tiny lights far away in fog)", "[media][sampling]") {
    CHECK(power_heuristic(3e19f, 1.0f) == 1.0f);
    CHECK(power_heuristic(1.0f, 3e19f) == 0.0f);
    CHECK(power_heuristic(3e19f, 3e19f) == Approx(0.5f));
    CHECK(power_heuristic(2.0f, 1.0f) == Approx(0.8f));
}

TEST_CASE("Each path vertex has its own sampler dimensions: two alpha layers of 0.5 pass 0.25", "[media][render]") {
    // Alpha pass-throughs used to reuse the dimensions of the vertex they skipped, so the
    // second layer repeated the first one's decision (0.5 instead of 0.25). With and without
    // media (the two integrator variants).
    for (bool fog : {false, true}) {
        SceneDesc s;
        add_emitter(s, Vec3(1.0f), 0.0);
        MaterialDesc veil = diffuse_material("veil", Vec3(0.0f));
        veil.alpha_mode = AlphaMode::Blend;
        veil.alpha = 0.5f;
        MaterialId vm = s.add_material(veil);
        for (double z : {0.5, 1.0}) {
            ObjectDesc q;
            q.shape = ShapeKind::Quad;
            q.material = vm;
            q.transform = compose_trs({0, 0, z}, {90, 0, 0}, {5, 1, 5});
            s.add_object(q);
        }
        s.fog.enabled = fog;
        s.fog.medium.sigma_a = Vec3(1e-7f);  // media on, no visible effect
        auto scene = bake(s);
        CHECK(scene->has_media() == fog);
        Estimate e = estimate(*scene, Ray{{0, 0, 2}, {0, 0, -1}}, 40000, 4, 8);
        INFO((fog ? "with" : "without") << " media: " << e.mean.x << " +- " << std::sqrt(e.var.x));
        check_close(e, Vec3d(0.25), 4.5, 1e-3);
    }
}
