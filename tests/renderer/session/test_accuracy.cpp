// Accuracy against time: light strategies, error metrics, the noise estimate, the denoiser and
// adaptive sampling (docs/accuracy-vs-time.md).
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/builtin_scenes.h"
#include "renderer/session/adaptive.h"
#include "renderer/integrator/aov.h"
#include "renderer/session/denoise.h"
#include "renderer/session/error_metrics.h"
#include "renderer/scene/render_scene.h"
#include "renderer/session/render_session.h"
#include "render_util.h"
#include "test_util.h"

using namespace ptcr;

namespace {

struct Rendered {
    std::shared_ptr<const RenderScene> scene;
    Camera camera;
    FilmSnapshot snap;
};

// Independent samples by default: the film's variance estimate, which these tests check against
// measured errors, is calibrated for them (with Sobol it overestimates; see below).
Rendered render(const SceneDesc& desc, int w, int h, uint64_t spp, uint64_t seed,
                LightStrategy strategy = LightStrategy::Mis, bool adaptive = false, BakeOptions bake = {},
                SamplerKind sampler = SamplerKind::Independent) {
    auto scene = test::bake_clean(desc, bake);
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.spp = spp;
    rs.seed = seed;
    rs.integrator.light_strategy = strategy;
    rs.integrator.sampler = sampler;
    rs.adaptive.enabled = adaptive;
    Camera cam(desc.cameras.at(0), w, h);
    RenderSession session(scene, cam, rs);
    session.run();
    REQUIRE(session.progress().invalid_samples == 0);
    return {scene, cam, session.snapshot()};
}

double lum(const std::vector<float>& rgb, size_t i) {
    return 0.2126 * double(rgb[3 * i]) + 0.7152 * double(rgb[3 * i + 1]) + 0.0722 * double(rgb[3 * i + 2]);
}

constexpr int kW = 32;

// A well-converged Cornell box, shared by the tests below (rendered once).
const FilmSnapshot& cornell_reference() {
    static const FilmSnapshot ref = render(make_cornell_box(), kW, kW, 1024, 99).snap;
    return ref;
}

// Mean z^2 of the difference of two renders over 4x4 blocks of pixels, in units of their
// combined variance estimates (about 1 when both estimate the same image).
double block_z2(const FilmSnapshot& a, const FilmSnapshot& b, int* blocks) {
    double z2 = 0;
    int n = 0;
    for (int by = 0; by < a.height; by += 4)
        for (int bx = 0; bx < a.width; bx += 4) {
            double d = 0, v = 0;
            for (int y = by; y < by + 4; ++y)
                for (int x = bx; x < bx + 4; ++x) {
                    size_t i = size_t(y) * a.width + x;
                    d += lum(a.rgb, i) - lum(b.rgb, i);
                    v += double(a.variance[i]) + double(b.variance[i]);
                }
            if (v <= 0) continue;
            z2 += d * d / v;
            ++n;
        }
    *blocks = n;
    return n ? z2 / n : 0.0;
}

}  // namespace

TEST_CASE("Every light strategy renders the same Cornell box (within the variance estimates)", "[accuracy][strategy]") {
    // A strategy whose weights do not sum to one (double counting or missing light) is off by
    // many standard errors over the 64 blocks; BSDF-only is noisy, so it gets more samples.
    const SceneDesc desc = make_cornell_box();
    const FilmSnapshot& mis = cornell_reference();
    for (auto [s, name, spp] : {std::tuple{LightStrategy::BsdfOnly, "bsdf-only", 512},
                                std::tuple{LightStrategy::NeeOnly, "nee-only", 128},
                                std::tuple{LightStrategy::Mixture, "mixture", 128},
                                std::tuple{LightStrategy::Mis, "mis", 128}}) {
        FilmSnapshot img = render(desc, kW, kW, uint64_t(spp), 7, s).snap;
        int n = 0;
        double z2 = block_z2(img, mis, &n);
        double ma = 0, mb = 0;
        for (size_t i = 0; i < img.variance.size(); ++i) ma += lum(img.rgb, i), mb += lum(mis.rgb, i);
        INFO(name << ": mean z^2 " << z2 << " over " << n << " blocks; mean luminance " << ma << " vs " << mb);
        REQUIRE(n == (kW / 4) * (kW / 4));
        CHECK(z2 > 0.4);
        CHECK(z2 < 1.8);
    }
}

TEST_CASE("NEE-only and BSDF-only differ in noise the expected way on the Cornell box", "[accuracy][strategy]") {
    // The small ceiling light is found far more reliably by light sampling.
    const SceneDesc desc = make_cornell_box();
    auto bsdf = estimate_noise(render(desc, kW, kW, 64, 3, LightStrategy::BsdfOnly).snap);
    auto nee = estimate_noise(render(desc, kW, kW, 64, 3, LightStrategy::NeeOnly).snap);
    auto mis = estimate_noise(render(desc, kW, kW, 64, 3, LightStrategy::Mis).snap);
    INFO("relMSE estimates: bsdf " << bsdf.relmse << " nee " << nee.relmse << " mis " << mis.relmse);
    CHECK(bsdf.relmse > 2.0 * nee.relmse);
    CHECK(mis.relmse < 1.2 * nee.relmse);
}

TEST_CASE("Error metrics: zero for identical images, the closed form for a constant offset", "[accuracy][metrics]") {
    const int w = 24, h = 16;
    test::Rng rng(5);
    std::vector<float> r(3 * w * h), x(3 * w * h);
    for (size_t i = 0; i < r.size(); ++i) r[i] = rng.uniform(0.1f, 0.9f);
    ErrorMetrics same = compare_images(r, r, w, h);
    CHECK(same.rmse == 0.0);
    CHECK(same.relmse == 0.0);
    CHECK(same.ssim == Approx(1.0).epsilon(1e-9));
    double want = 0;
    for (size_t i = 0; i < r.size(); ++i) {
        x[i] = r[i] + 0.05f;
        want += double(x[i] - r[i]) * double(x[i] - r[i]) / (double(r[i]) * double(r[i]) + 1e-2);
    }
    ErrorMetrics off = compare_images(x, r, w, h);
    CHECK(off.rmse == Approx(0.05).epsilon(1e-4));
    CHECK(off.relmse == Approx(want / double(r.size())).epsilon(1e-6));
    // Noise lowers SSIM; more noise lowers it more.
    std::vector<float> n1 = r, n2 = r;
    for (size_t i = 0; i < r.size(); ++i) {
        float e = rng.uniform(-1, 1);
        n1[i] += 0.05f * e, n2[i] += 0.2f * e;
    }
    double s1 = compare_images(n1, r, w, h).ssim, s2 = compare_images(n2, r, w, h).ssim;
    CHECK(s1 < 0.999);
    CHECK(s2 < s1);
}

TEST_CASE("The noise estimate predicts the measured error against a reference", "[accuracy][noise]") {
    // Per pixel, the film's variance of the mean is an estimate of the squared luminance error:
    // summed over the image (and four seeds), it matches the measured squared error within a
    // factor 2. (Per pixel the estimate is poor at low spp: heavy-tailed indirect light makes
    // the sample variance usually too low and sometimes far too high.)
    const FilmSnapshot& ref = cornell_reference();
    for (uint64_t spp : {16u, 64u}) {
        double measured = 0, predicted = 0;
        for (uint64_t seed = 11; seed < 15; ++seed) {
            FilmSnapshot img = render(make_cornell_box(), kW, kW, spp, seed).snap;
            for (size_t i = 0; i < img.variance.size(); ++i) {
                double d = lum(img.rgb, i) - lum(ref.rgb, i);
                measured += d * d - double(ref.variance[i]);  // minus the reference's own noise
                predicted += double(img.variance[i]);
            }
        }
        INFO(spp << " spp: measured " << measured << " predicted " << predicted);
        CHECK(measured / predicted > 0.5);
        CHECK(measured / predicted < 2.0);
    }
    // Four times the samples halve the estimated relative noise, as predicted_seconds_to_noise assumes.
    NoiseEstimate a = estimate_noise(render(make_cornell_box(), kW, kW, 32, 1).snap);
    NoiseEstimate b = estimate_noise(render(make_cornell_box(), kW, kW, 128, 2).snap);
    // (Heavy tails make the low-spp estimate typically low, so the ratio is a bit above 0.5.)
    CHECK(b.rel_noise / a.rel_noise > 0.4);
    CHECK(b.rel_noise / a.rel_noise < 0.65);
    CHECK(a.rel_std_error_mean > 0.0);
    CHECK(a.rel_std_error_mean < a.rel_noise);
    CHECK(predicted_seconds_to_noise(0.02, 0.01, 2.0) == Approx(6.0));
    CHECK(predicted_seconds_to_noise(0.005, 0.01, 2.0) == 0.0);
    CHECK(std::isinf(predicted_seconds_to_noise(0.0, 0.01, 2.0)));
}

TEST_CASE("With the Sobol sampler the noise estimate is an upper bound, and the error is lower", "[accuracy][noise][sobol]") {
    // Owen-scrambled Sobol points are not independent: the sample variance over n overstates
    // the error of their mean. Noise targets then stop late, never early; and at equal spp the
    // measured error is below that of independent samples.
    const FilmSnapshot& ref = cornell_reference();
    for (uint64_t spp : {16u, 64u}) {
        double measured_sobol = 0, predicted_sobol = 0, measured_indep = 0;
        for (uint64_t seed = 11; seed < 15; ++seed) {
            FilmSnapshot so = render(make_cornell_box(), kW, kW, spp, seed, LightStrategy::Mis, false, {},
                                     SamplerKind::Sobol).snap;
            FilmSnapshot in = render(make_cornell_box(), kW, kW, spp, seed).snap;
            for (size_t i = 0; i < so.variance.size(); ++i) {
                const double ds = lum(so.rgb, i) - lum(ref.rgb, i), di = lum(in.rgb, i) - lum(ref.rgb, i);
                measured_sobol += ds * ds - double(ref.variance[i]);
                measured_indep += di * di - double(ref.variance[i]);
                predicted_sobol += double(so.variance[i]);
            }
        }
        INFO(spp << " spp: Sobol measured " << measured_sobol << " predicted " << predicted_sobol
                 << "; independent measured " << measured_indep);
        CHECK(measured_sobol < predicted_sobol);
        CHECK(measured_sobol < 0.8 * measured_indep);
    }
}

TEST_CASE("A noise target stops the render once the estimate reaches it", "[accuracy][noise]") {
    Diagnostics d;
    SceneDesc desc = make_cornell_box();
    auto scene = RenderScene::bake(desc, {}, d);
    RenderSettings rs;
    rs.width = rs.height = kW;
    rs.spp = 0;
    rs.time_limit = 30.0;
    rs.noise_target = 0.05;
    rs.max_pass_spp = 8;
    RenderSession session(scene, Camera(desc.cameras[0], kW, kW), rs);
    session.run();
    FilmSnapshot s = session.snapshot();
    const double noise = estimate_noise(s).rel_noise;
    INFO("stopped at " << s.min_spp << " spp with noise " << noise);
    CHECK(noise <= 0.05);
    CHECK(s.min_spp >= 4);
    CHECK(session.progress().seconds < 30.0);
    // It stopped at the first pass boundary below the target: the image one pass earlier (the
    // same samples, as renders are deterministic for a seed) was still above it.
    REQUIRE(s.min_spp > 15);  // passes of 1, 2, 4, 8, 8, ...
    FilmSnapshot before = render(desc, kW, kW, s.min_spp - 8, 0, LightStrategy::Mis, false, {}, rs.integrator.sampler).snap;
    INFO("one pass earlier: " << before.min_spp << " spp, noise " << estimate_noise(before).rel_noise);
    CHECK(estimate_noise(before).rel_noise > 0.05);
}

TEST_CASE("Denoising lowers the relMSE of a low-spp Cornell box", "[accuracy][denoise]") {
    const FilmSnapshot& ref = cornell_reference();
    Rendered r = render(make_cornell_box(), kW, kW, 4, 21);
    AovImages aov = render_aovs(*r.scene, r.camera, 4, 0);
    const double raw = compare_images(r.snap.rgb, ref.rgb, kW, kW).relmse;
    const double den = compare_images(denoise(r.snap, aov, DenoiseSettings{}), ref.rgb, kW, kW).relmse;
    DenoiseSettings half;
    half.strength = 0.5f;
    const double mid = compare_images(denoise(r.snap, aov, half), ref.rgb, kW, kW).relmse;
    INFO("relMSE raw " << raw << " denoised " << den << " half strength " << mid);
    CHECK(den < 0.5 * raw);
    CHECK(mid < raw);
    DenoiseSettings off;
    off.strength = 0.0f;
    CHECK(denoise(r.snap, aov, off) == r.snap.rgb);
}

namespace {
// A synthetic frame: irradiance E (per pixel) times albedo, Gaussian-ish noise of relative
// size `noise`, with AOVs. `split` chooses what changes at the vertical edge at x = w/2.
struct Synthetic {
    FilmSnapshot snap;
    AovImages aov;
    std::vector<float> truth;
};
Synthetic synthetic(int w, int h, int split, float noise, uint64_t seed) {
    Synthetic s;
    s.snap.width = s.aov.width = w;
    s.snap.height = s.aov.height = h;
    const size_t n = size_t(w) * h;
    s.snap.rgb.resize(3 * n);
    s.snap.variance.resize(n);
    s.aov.albedo.resize(3 * n);
    s.aov.normal.resize(3 * n);
    s.aov.position.resize(3 * n);
    s.aov.depth.assign(n, 2.0f);
    s.aov.coverage.assign(n, 1.0f);
    s.truth.resize(3 * n);
    test::Rng rng(seed);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            const bool right = x >= w / 2;
            float albedo = split == 1 && right ? 0.9f : 0.3f;
            float irr = split == 2 && right ? 0.2f : 1.0f;
            Vec3 nrm = split == 2 && right ? Vec3(1, 0, 0) : Vec3(0, 0, 1);
            float t = albedo * irr;
            float e = (rng.uniform() + rng.uniform() + rng.uniform() - 1.5f) * 2.0f;  // var 1
            for (int c = 0; c < 3; ++c) {
                s.aov.albedo[3 * i + c] = albedo;
                s.aov.normal[3 * i + c] = nrm[c];
                s.truth[3 * i + c] = t;
                s.snap.rgb[3 * i + c] = t * (1.0f + noise * e);
            }
            s.snap.variance[i] = (noise * t) * (noise * t);
        }
    s.snap.min_spp = 16;
    return s;
}
double edge_error(const std::vector<float>& img, const std::vector<float>& truth, int w, int h) {
    double e = 0;
    for (int y = 0; y < h; ++y)
        for (int x = w / 2 - 2; x < w / 2 + 2; ++x)
            for (int c = 0; c < 3; ++c) {
                size_t i = 3 * (size_t(y) * w + x) + c;
                e += (double(img[i]) - double(truth[i])) * (double(img[i]) - double(truth[i]));
            }
    return e;
}
}  // namespace

TEST_CASE("The denoiser keeps albedo and normal edges sharp", "[accuracy][denoise]") {
    for (int split : {1, 2}) {
        Synthetic s = synthetic(48, 32, split, 0.2f, 3 + split);
        std::vector<float> out = denoise(s.snap, s.aov, DenoiseSettings{});
        const double before = edge_error(s.snap.rgb, s.truth, 48, 32), after = edge_error(out, s.truth, 48, 32);
        // Without guides, the same filter smears the step (the test can fail).
        AovImages none;
        const double unguided = edge_error(denoise(s.snap, none, DenoiseSettings{}), s.truth, 48, 32);
        INFO((split == 1 ? "albedo" : "normal") << " edge: squared error at the edge " << before << " -> " << after
                                                << " (unguided " << unguided << ")");
        CHECK(after <= before);
        CHECK(after < unguided);
        CHECK(compare_images(out, s.truth, 48, 32).relmse < 0.5 * compare_images(s.snap.rgb, s.truth, 48, 32).relmse);
    }
}

TEST_CASE("Denoising a constant image leaves it constant; the median removes a firefly", "[accuracy][denoise]") {
    Synthetic s = synthetic(20, 20, 0, 0.0f, 1);
    test::Rng rng(2);
    for (size_t i = 0; i < s.snap.rgb.size(); ++i) s.snap.rgb[i] = 0.7f;
    for (size_t i = 0; i < s.snap.variance.size(); ++i) {
        s.snap.variance[i] = rng.uniform(0.0f, 0.1f);  // noisy estimates do not matter
        s.aov.depth[i] = rng.uniform(1.0f, 3.0f);
    }
    for (float v : denoise(s.snap, s.aov, DenoiseSettings{})) REQUIRE(v == Approx(0.7f).epsilon(1e-5));
    std::vector<float> img(3 * 9 * 9, 0.5f);
    img[3 * (4 * 9 + 4) + 1] = 100.0f;
    std::vector<float> med = median_3x3(img, 9, 9);
    for (float v : med) CHECK(v == 0.5f);
    std::vector<float> half = median_3x3(img, 9, 9, 0.5f);
    CHECK(half[3 * (4 * 9 + 4) + 1] == Approx(50.25f));
}

namespace {
// Half the view is a constant background (no noise), half a floor lit by a small light.
SceneDesc noisy_and_flat() {
    SceneDesc s;
    MaterialId fm = s.add_material(diffuse_material("floor", Vec3(0.7f)));
    MaterialId lm = s.add_material(diffuse_material("lamp", Vec3(0.0f), Vec3(40.0f)));
    ObjectDesc f;
    f.shape = ShapeKind::Quad;
    f.material = fm;
    f.transform = scale_matrix({20, 1, 20});
    s.add_object(f);
    ObjectDesc l;
    l.shape = ShapeKind::Quad;
    l.material = lm;
    l.transform = compose_trs({0, 1.5, 0}, {180, 0, 0}, {0.2, 1, 0.2});
    s.add_object(l);
    CameraDesc cam;
    cam.position = {0, 0.6, 4};
    cam.target = {0, 0.6, 0};
    cam.vfov_deg = 60;
    s.add_camera(cam);
    return s;
}
}  // namespace

TEST_CASE("Adaptive sampling: no pixel starves, the noisy half gets more, the error drops", "[accuracy][adaptive]") {
    const SceneDesc desc = noisy_and_flat();
    BakeOptions bake;
    bake.background_override = Vec3(0.5f);
    const int W = 32;
    const FilmSnapshot ref = render(desc, W, W, 1024, 5, LightStrategy::Mis, false, bake).snap;
    Rendered uni = render(desc, W, W, 64, 6, LightStrategy::Mis, false, bake);
    Rendered ada = render(desc, W, W, 64, 6, LightStrategy::Mis, true, bake);
    const AdaptiveSettings as;
    // (a) Every pixel has the uniform warm-up samples and its share of each adaptive pass.
    CHECK(ada.snap.min_spp >= as.uniform_spp + uint64_t((64 - as.uniform_spp) * as.min_fraction) - 3);
    CHECK(ada.snap.mean_spp == Approx(64.0).epsilon(0.02));
    // (b) The floor (noisy) gets more samples per pixel than the background (exact).
    double flat = 0, noisy = 0;
    int n_flat = 0, n_noisy = 0;
    for (size_t i = 0; i < uni.snap.variance.size(); ++i) {
        if (uni.snap.variance[i] == 0.0f) flat += ada.snap.counts[i], ++n_flat;
        else noisy += ada.snap.counts[i], ++n_noisy;
    }
    REQUIRE(n_flat > W * W / 4);
    REQUIRE(n_noisy > W * W / 4);
    INFO("mean samples: background " << flat / n_flat << ", floor " << noisy / n_noisy);
    CHECK(noisy / n_noisy > 1.5 * flat / n_flat);
    // (c) At the same number of samples (and about the same time), the relMSE is lower.
    const double e_uni = compare_images(uni.snap.rgb, ref.rgb, W, W).relmse;
    const double e_ada = compare_images(ada.snap.rgb, ref.rgb, W, W).relmse;
    INFO("relMSE uniform " << e_uni << " adaptive " << e_ada);
    CHECK(e_ada < 0.85 * e_uni);
    // The allocation itself never goes below the floor share.
    auto alloc = adaptive_allocation(uni.snap, 8, as, 3);
    uint64_t total = 0;
    for (uint32_t a : alloc) {
        CHECK(a >= 2);
        total += a;
    }
    CHECK(double(total) == Approx(8.0 * W * W).epsilon(0.02));
}
