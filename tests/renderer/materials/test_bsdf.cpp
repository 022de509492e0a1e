// The material model: every lobe and the combined glTF BSDF against its pdf (chi-square),
// energy (furnace), reciprocity, and no NaN or Inf in hard cases.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "chi2.h"
#include "renderer/materials/bsdf_tables.h"
#include "renderer/materials/material.h"
#include "renderer/materials/pbr_bsdf.h"
#include "renderer/sampling/sampler.h"
#include "test_util.h"

using namespace ptcr;

namespace {

struct Case {
    std::string name;
    PbrParams p;
};

PbrParams base_params() {
    PbrParams p;
    p.base_color = Vec3(0.8f, 0.6f, 0.4f);
    p.specular = 1.0f;
    return p;
}

std::vector<Case> rough_cases() {
    std::vector<Case> c;
    for (float r : {0.1f, 0.5f, 1.0f}) {
        PbrParams d = base_params();
        d.roughness = r;
        c.push_back({"dielectric r" + std::to_string(r), d});
        PbrParams m = base_params();
        m.metallic = 1.0f;
        m.roughness = r;
        c.push_back({"metal r" + std::to_string(r), m});
    }
    for (float r : {0.2f, 0.7f}) {
        PbrParams g = base_params();
        g.transmission = 1.0f;
        g.thin_walled = false;
        g.roughness = r;
        c.push_back({"rough glass r" + std::to_string(r), g});
    }
    PbrParams thin = base_params();
    thin.transmission = 1.0f;
    thin.thin_walled = true;
    thin.roughness = 0.4f;
    c.push_back({"thin rough glass", thin});
    PbrParams coat = base_params();
    coat.metallic = 1.0f;
    coat.roughness = 0.6f;
    coat.clearcoat = 1.0f;
    coat.clearcoat_roughness = 0.3f;
    c.push_back({"clearcoat over metal", coat});
    PbrParams sheen = base_params();
    sheen.specular = 0.0f;
    sheen.sheen_color = Vec3(0.9f, 0.5f, 0.5f);
    sheen.sheen_roughness = 0.5f;
    c.push_back({"sheen over diffuse", sheen});
    PbrParams all = base_params();
    all.metallic = 0.3f;
    all.roughness = 0.45f;
    all.transmission = 0.5f;
    all.thin_walled = false;
    all.clearcoat = 0.5f;
    all.clearcoat_roughness = 0.2f;
    all.sheen_color = Vec3(0.3f);
    all.sheen_roughness = 0.3f;
    c.push_back({"everything", all});
    return c;
}

Vec3 wo_at(float cos_theta) {
    float s = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
    return glm::normalize(Vec3(s * 0.8f, s * 0.6f, cos_theta));
}

// Mean of f |cos| / pdf over BSDF samples: the directional albedo.
double albedo(const PbrBsdf& b, const Vec3& wo, int n, uint64_t seed, double* max_w = nullptr) {
    IndependentSampler s(seed);
    double sum = 0, mw = 0;
    for (int i = 0; i < n; ++i) {
        s.start(0, static_cast<uint64_t>(i));
        float uc = s.get1d();
        auto bs = b.sample(wo, s.get2d(), uc);
        if (!bs) continue;
        double w = double(luminance(bs->f)) * std::fabs(double(bs->wi.z)) / double(bs->pdf);
        if (bs->transmission) w *= double(bs->eta) * double(bs->eta);  // undo radiance scaling
        sum += w;
        mw = std::max(mw, w);
    }
    if (max_w) *max_w = mw;
    return sum / n;
}

}  // namespace

TEST_CASE("Every rough lobe and the combined BSDF match their pdf (chi-square)", "[chi2][bsdf]") {
    const auto cases = rough_cases();
    const float angles[] = {0.9f, 0.4f, 0.05f};  // includes grazing incidence
    const int n_tests = static_cast<int>(cases.size()) * 3 + 2;
    for (const Case& c : cases)
        for (float ct0 : angles) {
            // Narrow lobes at grazing angles are thinner than the binning can integrate: they
            // are tested at 0.9 and 0.4 only (the NaN test below covers grazing down to 1e-7).
            const float min_r = c.p.clearcoat > 0.0f ? std::min(c.p.roughness, c.p.clearcoat_roughness) : c.p.roughness;
            if (ct0 < 0.1f && min_r < 0.4f) continue;
            const float ct = ct0;
            PbrBsdf b(c.p);
            Vec3 wo = wo_at(ct);
            IndependentSampler s(17);
            test::Chi2Options o;
            o.num_tests = n_tests;
            o.samples = 200000;
            o.theta_res = 20;
            o.phi_res = 40;
            if (c.p.roughness <= 0.2f && c.p.transmission == 0.0f) {
                // Zoom on the narrow specular peak around the mirror direction; everything
                // outside the 30-degree cone (the diffuse lobe) is one extra cell.
                o.axis = Vec3(-wo.x, -wo.y, wo.z);
                o.z_min = std::cos(30.0 * M_PI / 180.0);
                o.substeps = 16;
            } else if (c.p.roughness <= 0.2f) {
                o.substeps = 32;
            }
            auto r = test::chi2_test(
                [&](int i) -> std::optional<Vec3> {
                    s.start(3, static_cast<uint64_t>(i));
                    float uc = s.get1d();
                    auto bs = b.sample(wo, s.get2d(), uc);
                    if (!bs) return std::nullopt;
                    REQUIRE_FALSE(bs->specular);
                    return bs->wi;
                },
                [&](const Vec3& w) { return double(b.pdf(wo, w)); }, o);
            INFO(c.name << " cos " << ct << ": " << r.message << " integral " << r.pdf_integral);
            REQUIRE(r.passed);
            // The pdf integrates to at most 1 (less where samples fail, e.g. below the horizon).
            if (o.z_min <= -1.0) {
                CHECK(r.pdf_integral <= 1.02);
                CHECK(r.pdf_integral > 0.5);
            }
        }
    // Inside a rough glass volume, including total internal reflection.
    for (float ct : {-0.9f, -0.3f}) {
        PbrParams g = base_params();
        g.transmission = 1.0f;
        g.thin_walled = false;
        g.roughness = 0.5f;
        PbrBsdf b(g);
        Vec3 wo = wo_at(-ct);
        wo.z = -wo.z;
        IndependentSampler s(23);
        test::Chi2Options o;
        o.num_tests = n_tests;
        o.samples = 200000;
        auto r = test::chi2_test(
            [&](int i) -> std::optional<Vec3> {
                s.start(4, static_cast<uint64_t>(i));
                float uc = s.get1d();
                auto bs = b.sample(wo, s.get2d(), uc);
                if (!bs) return std::nullopt;
                return bs->wi;
            },
            [&](const Vec3& w) { return double(b.pdf(wo, w)); }, o);
        INFO("glass from inside cos " << ct << ": " << r.message);
        REQUIRE(r.passed);
    }
}

TEST_CASE("eval, pdf and sample agree", "[bsdf]") {
    for (const Case& c : rough_cases()) {
        PbrBsdf b(c.p);
        IndependentSampler s(5);
        for (float ct : {0.8f, 0.2f}) {
            Vec3 wo = wo_at(ct);
            for (int i = 0; i < 2000; ++i) {
                s.start(9, static_cast<uint64_t>(i));
                float uc = s.get1d();
                auto bs = b.sample(wo, s.get2d(), uc);
                if (!bs) continue;
                INFO(c.name);
                REQUIRE(bs->pdf == Approx(b.pdf(wo, bs->wi)).epsilon(1e-3).margin(1e-6));
                Vec3 f = b.eval(wo, bs->wi);
                for (int ch = 0; ch < 3; ++ch) REQUIRE(bs->f[ch] == Approx(f[ch]).epsilon(1e-3).margin(1e-6));
            }
        }
    }
}

TEST_CASE("Reflection is reciprocal; refraction obeys generalized reciprocity", "[bsdf]") {
    test::Rng rng(31);
    for (const Case& c : rough_cases()) {
        PbrBsdf b(c.p);
        for (int i = 0; i < 500; ++i) {
            Vec3 a = rng.unit_vector(), d = rng.unit_vector();
            a.z = std::fabs(a.z) + 0.01f;
            a = glm::normalize(a);
            if (c.p.transmission == 0.0f || c.p.thin_walled) d.z = std::fabs(d.z) + 0.01f;
            d = glm::normalize(d);
            Vec3 f1 = b.eval(a, d), f2 = b.eval(d, a);
            INFO(c.name << " i " << i);
            if (a.z * d.z > 0) {
                REQUIRE(f1.x == Approx(f2.x).epsilon(2e-3).margin(1e-5));
                REQUIRE(f1.z == Approx(f2.z).epsilon(2e-3).margin(1e-5));
            } else if (!c.p.thin_walled && c.p.transmission == 1.0f && c.p.clearcoat == 0.0f) {
                // f(wo, wi) / eta_i^2 = f(wi, wo) / eta_o^2, with a outside (eta 1) and d inside.
                float eta = c.p.ior;
                REQUIRE(f1.x * eta * eta == Approx(f2.x).epsilon(2e-3).margin(1e-5));
            }
        }
    }
}

TEST_CASE("Furnace: diffuse albedo 1 reflects exactly 1", "[furnace][bsdf]") {
    PbrParams p;
    p.base_color = Vec3(1.0f);
    p.specular = 0.0f;
    PbrBsdf b(p);
    for (float ct : {1.0f, 0.5f, 0.1f}) CHECK(albedo(b, wo_at(ct), 100000, 1) == Approx(1.0).epsilon(1e-3));
}

TEST_CASE("Furnace: a specular layer over a white diffuse base conserves energy", "[furnace][bsdf]") {
    for (float r : {0.0f, 0.1f, 0.3f, 0.6f, 1.0f}) {
        PbrParams p;
        p.base_color = Vec3(1.0f);
        p.specular = 1.0f;
        p.roughness = r;
        PbrBsdf b(p);
        for (float ct : {0.9f, 0.5f, 0.15f}) {
            double e = albedo(b, wo_at(ct), 200000, 2);
            INFO("roughness " << r << " cos " << ct << " albedo " << e);
            CHECK(e > 0.97);
            CHECK(e < 1.01);
        }
    }
}

TEST_CASE("Furnace: rough white metal with compensation keeps 0.95..1 at every roughness", "[furnace][bsdf]") {
    for (int i = 0; i <= 10; ++i) {
        PbrParams p;
        p.base_color = Vec3(1.0f);
        p.metallic = 1.0f;
        p.roughness = 0.1f * static_cast<float>(i);
        PbrBsdf b(p);
        for (float ct : {0.9f, 0.5f, 0.2f}) {
            double e = albedo(b, wo_at(ct), 200000, 3);
            INFO("roughness " << p.roughness << " cos " << ct << " albedo " << e);
            CHECK(e >= 0.95);
            CHECK(e <= 1.01);
        }
    }
}

TEST_CASE("Furnace: smooth and rough glass, thin slabs keep 0.97..1 at every roughness", "[furnace][bsdf]") {
    // With the multiple-scattering lobes (renderer/materials/dielectric_tables.h); without them
    // a thick interface at roughness 1 kept 0.45 from inside and a thin slab 0.5.
    for (float r : {0.0f, 0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f, 1.0f}) {
        for (bool thin : {false, true}) {
            PbrParams p;
            p.base_color = Vec3(1.0f);
            p.transmission = 1.0f;
            p.thin_walled = thin;
            p.roughness = r;
            PbrBsdf b(p);
            for (float ct : {0.9f, 0.3f, -0.7f, -0.2f}) {
                if (thin && ct < 0) continue;
                Vec3 wo = wo_at(std::fabs(ct));
                if (ct < 0) wo.z = -wo.z;
                double e = albedo(b, wo, 200000, 4);
                INFO("glass r " << r << (thin ? " thin" : " thick") << " cos " << ct << " albedo " << e);
                CHECK(e <= 1.01);
                if (r == 0.0f) CHECK(e == Approx(1.0).epsilon(2e-3));  // R + T = 1 exactly
                else CHECK(e >= 0.97);
            }
        }
    }
    // Other indices of refraction, below 1 too (an air bubble in water: the sides swap).
    for (float ior : {1.1f, 1.33f, 2.0f, 2.9f, 0.75f})
        for (float r : {0.3f, 0.7f, 1.0f}) {
            PbrParams p;
            p.base_color = Vec3(1.0f);
            p.transmission = 1.0f;
            p.ior = ior;
            p.roughness = r;
            PbrBsdf b(p);
            for (float ct : {0.8f, 0.3f, -0.8f, -0.3f}) {
                Vec3 wo = wo_at(std::fabs(ct));
                if (ct < 0) wo.z = -wo.z;
                double e = albedo(b, wo, 100000, 6);
                INFO("glass ior " << ior << " r " << r << " cos " << ct << " albedo " << e);
                CHECK(e >= 0.97);
                CHECK(e <= 1.01);
            }
        }
    // Every test material, at many angles: never above 1 beyond noise.
    for (const Case& c : rough_cases()) {
        PbrParams p = c.p;
        p.base_color = Vec3(1.0f);
        PbrBsdf b(p);
        for (float ct : {0.95f, 0.6f, 0.3f, 0.05f}) {
            double e = albedo(b, wo_at(ct), 100000, 5);
            INFO(c.name << " cos " << ct << " albedo " << e);
            CHECK(e <= 1.01);
        }
    }
}

TEST_CASE("No NaN or Inf in hard cases", "[bsdf][robustness]") {
    std::vector<PbrParams> hard;
    for (float r : {0.0f, 1e-4f, 0.02f, 1.0f})
        for (float ior : {1.0f, 1.0001f, 1.5f, 3.0f})
            for (float metal : {0.0f, 1.0f})
                for (float tr : {0.0f, 1.0f}) {
                    PbrParams p = base_params();
                    p.roughness = r;
                    p.ior = ior;
                    p.metallic = metal;
                    p.transmission = tr;
                    p.thin_walled = (static_cast<int>(r * 100) % 2) == 0;
                    p.clearcoat = tr;
                    p.clearcoat_roughness = r;
                    p.sheen_color = Vec3(metal);
                    p.sheen_roughness = r;
                    hard.push_back(p);
                }
    const float cosines[] = {1.0f, 0.5f, 1e-3f, 1e-7f, -1e-7f, -0.3f, -1.0f};
    IndependentSampler s(77);
    uint64_t n = 0, bad = 0;
    for (const PbrParams& p : hard) {
        PbrBsdf pb(p);
        // Shading normals tilted far from (even below) the geometric normal.
        for (const Vec3& ns : {Vec3(0, 0, 1), glm::normalize(Vec3(0.9f, 0, 0.1f)), Vec3(0, 0, -1)}) {
            Bsdf b(pb, ns, Vec3(0, 0, 1), wo_at(0.5f), !(p.transmission > 0 && !p.thin_walled));
            for (float ct : cosines) {
                Vec3 wo = wo_at(std::fabs(ct));
                if (ct < 0) wo.z = -wo.z;
                for (int i = 0; i < 7500; ++i) {  // 10^7 samples in all
                    s.start(n, static_cast<uint64_t>(i));
                    float uc = s.get1d();
                    auto bs = b.sample(wo, s.get2d(), uc);
                    ++n;
                    if (!bs) continue;
                    Vec3 w = bs->f * b.abs_cos(bs->wi) / bs->pdf;
                    if (!is_finite(w) || !is_finite(bs->wi) || !std::isfinite(bs->pdf)) ++bad;
                    Vec3 f = b.eval(wo, bs->wi);
                    float pdf = b.pdf(wo, bs->wi);
                    if (!is_finite(f) || !std::isfinite(pdf)) ++bad;
                }
            }
        }
    }
    INFO(bad << " non-finite of " << n);
    REQUIRE(n >= 10000000);
    REQUIRE(bad == 0);
}

TEST_CASE("Albedo tables are consistent with the lobes they describe", "[bsdf]") {
    const BsdfTables& t = bsdf_tables();
    // F = 1 albedo of GGX is 1 for a mirror and decreases with roughness at grazing angles.
    CHECK(t.ggx_a(1.0f, 0.0f) + t.ggx_b(1.0f, 0.0f) == Approx(1.0f).epsilon(1e-4));
    CHECK(t.ggx_a(0.2f, 1.0f) + t.ggx_b(0.2f, 1.0f) < 0.8f);
    // Table against a fresh Monte Carlo estimate at an off-grid point.
    PbrParams p;
    p.base_color = Vec3(1.0f);
    p.metallic = 1.0f;
    p.roughness = 0.55f;
    GgxReflectionLobe lobe{GgxDistribution(0.55f * 0.55f), Vec3(1.0f), Vec3(1.0f)};
    IndependentSampler s(3);
    Vec3 wo = wo_at(0.37f);
    double sum = 0;
    const int N = 200000;
    for (int i = 0; i < N; ++i) {
        s.start(0, static_cast<uint64_t>(i));
        auto bs = lobe.sample(wo, s.get2d());
        if (bs) sum += double(bs->f.x * bs->wi.z / bs->pdf);
    }
    CHECK(t.ggx_a(0.37f, 0.55f) + t.ggx_b(0.37f, 0.55f) == Approx(sum / N).epsilon(0.01));
}

TEST_CASE("The base-lobes BSDF is the full model for materials without sheen, clear coat or transmission",
          "[bsdf][specialize]") {
    // PbrBaseBsdf leaves the layer and transmission code out; for the materials it is chosen
    // for (base_lobes_only), every value must be the full model's, bit for bit, so the
    // specialization changes speed and nothing else.
    test::Rng rng(77);
    int cases = 0;
    for (int k = 0; k < 300; ++k) {
        PbrParams p;
        p.base_color = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
        p.metallic = k % 4 == 0 ? 0.0f : k % 4 == 1 ? 1.0f : rng.uniform();
        p.roughness = k % 7 == 0 ? 0.0f : rng.uniform();
        p.specular = rng.uniform();
        p.specular_color = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
        p.ior = 1.0f + 1.5f * rng.uniform();
        p.edge_tint = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
        REQUIRE(base_lobes_only(p));
        const PbrBsdf full(p);
        const PbrBaseBsdf base(p);
        REQUIRE(full.is_specular() == base.is_specular());
        REQUIRE(!base.has_transmission());
        for (int d = 0; d < 50; ++d) {
            const Vec3 wo = rng.unit_vector(), wi = rng.unit_vector();
            if (wo.z <= 0.0f) continue;
            ++cases;
            const Vec3 fa = full.eval(wo, wi), fb = base.eval(wo, wi);
            REQUIRE(fa.x == fb.x);
            REQUIRE(fa.y == fb.y);
            REQUIRE(fa.z == fb.z);
            REQUIRE(full.pdf(wo, wi) == base.pdf(wo, wi));
            const Vec2 u(rng.uniform(), rng.uniform());
            const float uc = rng.uniform();
            auto sa = full.sample(wo, u, uc), sb = base.sample(wo, u, uc);
            REQUIRE(sa.has_value() == sb.has_value());
            if (!sa) continue;
            REQUIRE(sa->wi == sb->wi);
            REQUIRE(sa->f == sb->f);
            REQUIRE(sa->pdf == sb->pdf);
            REQUIRE(sa->specular == sb->specular);
        }
    }
    CHECK(cases > 5000);
    // A material with a layer is not base-only.
    PbrParams coat;
    coat.clearcoat = 0.5f;
    PbrParams sheen;
    sheen.sheen_color = Vec3(0.1f);
    PbrParams glass;
    glass.transmission = 1.0f;
    CHECK(!base_lobes_only(coat));
    CHECK(!base_lobes_only(sheen));
    CHECK(!base_lobes_only(glass));
}

TEST_CASE("A tilted clear coat (its own normal map) matches its pdf, is reciprocal and keeps energy", "[chi2][bsdf][coat]") {
    PbrParams p = base_params();
    p.metallic = 1.0f;
    p.roughness = 0.6f;
    p.clearcoat = 1.0f;
    p.clearcoat_roughness = 0.35f;
    const Vec3 tilt = glm::normalize(Vec3(0.35f, -0.2f, 1.0f));
    auto make = [&] {
        PbrBsdf b(p);
        b.set_coat_normal(tilt);
        return b;
    };
    for (float ct : {0.9f, 0.5f}) {
        PbrBsdf b = make();
        const Vec3 wo = wo_at(ct);
        IndependentSampler s(41);
        test::Chi2Options o;
        o.num_tests = 3;
        o.samples = 200000;
        auto r = test::chi2_test(
            [&](int i) -> std::optional<Vec3> {
                s.start(6, static_cast<uint64_t>(i));
                float uc = s.get1d();
                auto bs = b.sample(wo, s.get2d(), uc);
                if (!bs) return std::nullopt;
                CHECK(bs->pdf == Approx(b.pdf(wo, bs->wi)).epsilon(1e-3).margin(1e-6));
                return bs->wi;
            },
            [&](const Vec3& w) { return double(b.pdf(wo, w)); }, o);
        INFO("tilted coat cos " << ct << ": " << r.message);
        REQUIRE(r.passed);
    }
    // The tilt moves the coat's highlight: the mirror of wo about the coat normal is brighter
    // with the tilt than the mirror about the shading normal.
    {
        PbrParams q = p;
        q.clearcoat_roughness = 0.1f;
        PbrBsdf flat(q), tilted(q);
        tilted.set_coat_normal(tilt);
        const Vec3 wo = wo_at(0.8f);
        const Vec3 r_tilt = glm::reflect(-wo, tilt), r_flat(-wo.x, -wo.y, wo.z);
        CHECK(luminance(tilted.eval(wo, r_tilt)) > 2.0f * luminance(flat.eval(wo, r_tilt)));
        CHECK(luminance(flat.eval(wo, r_flat)) > 2.0f * luminance(tilted.eval(wo, r_flat)));
    }
    test::Rng rng(43);
    PbrBsdf b = make();
    for (int i = 0; i < 500; ++i) {
        Vec3 a = rng.unit_vector(), d = rng.unit_vector();
        a.z = std::fabs(a.z) + 0.01f;
        d.z = std::fabs(d.z) + 0.01f;
        a = glm::normalize(a);
        d = glm::normalize(d);
        Vec3 f1 = b.eval(a, d), f2 = b.eval(d, a);
        REQUIRE(f1.x == Approx(f2.x).epsilon(2e-3).margin(1e-5));
    }
    PbrParams white = p;
    white.base_color = Vec3(1.0f);
    PbrBsdf w(white);
    w.set_coat_normal(tilt);
    for (float ct : {0.95f, 0.5f, 0.15f}) {
        double e = albedo(w, wo_at(ct), 100000, 7);
        INFO("cos " << ct << " albedo " << e);
        CHECK(e <= 1.01);
        CHECK(e > 0.8);
    }
}
