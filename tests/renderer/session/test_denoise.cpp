// The live denoiser: guides accumulated by the film while rendering (the same images as the
// AOV pass), its error on a real render, no invented colour, and non-finite input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/builtin_scenes.h"
#include "renderer/integrator/aov.h"
#include "renderer/session/denoise.h"
#include "renderer/session/error_metrics.h"
#include "renderer/session/render_session.h"
#include "render_util.h"
#include "test_util.h"

using namespace ptcr;

namespace {
constexpr int kW = 32;

struct Rendered {
    std::shared_ptr<const RenderScene> scene;
    Camera camera;
    FilmSnapshot snap;
};

Rendered render_cornell(uint64_t spp, uint64_t seed, int size = kW) {
    SceneDesc desc = make_cornell_box();
    auto scene = test::bake_clean(desc, {});
    RenderSettings rs;
    rs.width = rs.height = size;
    rs.spp = spp;
    rs.seed = seed;
    Camera cam(desc.cameras.at(0), size, size);
    RenderSession session(scene, cam, rs);
    session.run();
    return {scene, cam, session.snapshot()};
}

double mean_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
    double d = 0;
    for (size_t i = 0; i < a.size(); ++i) d += std::fabs(double(a[i]) - double(b[i]));
    return d / double(a.size());
}
}  // namespace

TEST_CASE("The film's guides are the AOV pass's images, from the render's own paths", "[denoise][aov]") {
    const Rendered r = render_cornell(64, 3);
    REQUIRE(r.snap.guides);
    const AovImages& g = *r.snap.guides;
    const AovImages a = render_aovs(*r.scene, r.camera, 64, 0);
    REQUIRE(g.width == kW);
    REQUIRE(g.height == kW);
    REQUIRE(g.albedo.size() == a.albedo.size());
    // Different sample positions, the same quantities: per pixel they agree up to the sampling
    // of edges, so the image means agree closely and most pixels match.
    INFO("albedo " << mean_abs_diff(g.albedo, a.albedo) << " normal " << mean_abs_diff(g.normal, a.normal) << " depth "
                   << mean_abs_diff(g.depth, a.depth) << " coverage " << mean_abs_diff(g.coverage, a.coverage));
    CHECK(mean_abs_diff(g.albedo, a.albedo) < 0.01);
    CHECK(mean_abs_diff(g.normal, a.normal) < 0.02);
    CHECK(mean_abs_diff(g.depth, a.depth) < 0.02 * 4.0);  // the box is about 4 units deep
    CHECK(mean_abs_diff(g.coverage, a.coverage) < 0.01);
    double albedo_sum = 0;
    for (float v : g.albedo) albedo_sum += double(v);
    CHECK(albedo_sum > 0.1 * double(g.albedo.size()));  // not empty
}

TEST_CASE("Denoising with the film's guides lowers the error of a 4-spp Cornell box (Sobol)", "[denoise][accuracy]") {
    // 64x64: at 32x32 the box's edges are a large share of the pixels and no filter gains
    // much. Measured: relMSE 0.031 raw, 0.016 denoised.
    constexpr int kSize = 64;
    const Rendered ref = render_cornell(512, 99, kSize);
    for (uint64_t seed : {21u, 22u}) {
        const Rendered r = render_cornell(4, seed, kSize);
        REQUIRE(r.snap.sampler == SamplerKind::Sobol);
        const double raw = compare_images(r.snap.rgb, ref.snap.rgb, kSize, kSize).relmse;
        const double den = compare_images(denoise(r.snap, DenoiseSettings{}), ref.snap.rgb, kSize, kSize).relmse;
        INFO("seed " << seed << ": relMSE raw " << raw << " denoised " << den);
        CHECK(den < 0.65 * raw);
    }
}

TEST_CASE("The denoiser never adds a colour the raw image does not have", "[denoise]") {
    // A grey wall beside a dark red one (albedo 0.03, 0.001, 0.001: where dividing by the
    // albedo amplifies noise 30-1000x): the grey wall stays grey, and every output value lies
    // within the raw range of its neighbourhood.
    const int w = 40, h = 24;
    const size_t n = size_t(w) * h;
    FilmSnapshot s;
    s.width = w, s.height = h, s.min_spp = 8;
    s.rgb.resize(3 * n), s.variance.resize(n), s.counts.assign(n, 8);
    auto guides = std::make_shared<AovImages>();
    AovImages& g = *guides;
    g.width = w, g.height = h;
    g.albedo.resize(3 * n), g.normal.resize(3 * n), g.position.assign(3 * n, 0.0f);
    g.depth.assign(n, 2.0f), g.coverage.assign(n, 1.0f);
    test::Rng rng(7);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            const Vec3 alb = x < w / 2 ? Vec3(0.5f) : Vec3(0.03f, 0.001f, 0.001f);
            for (int c = 0; c < 3; ++c) {
                g.albedo[3 * i + c] = alb[c];
                g.normal[3 * i + c] = c == 2 ? 1.0f : 0.0f;
                const float e = (rng.uniform() + rng.uniform() + rng.uniform() - 1.5f) * 2.0f;
                s.rgb[3 * i + c] = std::max(0.0f, alb[c] * (1.0f + 0.5f * e));
            }
            const float l = 0.2126f * s.rgb[3 * i] + 0.7152f * s.rgb[3 * i + 1] + 0.0722f * s.rgb[3 * i + 2];
            s.variance[i] = 0.25f * l * l / 8.0f;
        }
    s.guides = guides;
    const std::vector<float> out = denoise(s, DenoiseSettings{});
    double red = 0, green = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            if (x < w / 2 - 2) red += double(out[3 * i]), green += double(out[3 * i + 1]);
            for (int c = 0; c < 3; ++c) {
                float lo = 1e30f, hi = -1e30f;
                for (int yy = std::max(0, y - 2); yy <= std::min(h - 1, y + 2); ++yy)
                    for (int xx = std::max(0, x - 2); xx <= std::min(w - 1, x + 2); ++xx) {
                        lo = std::min(lo, s.rgb[3 * (size_t(yy) * w + xx) + c]);
                        hi = std::max(hi, s.rgb[3 * (size_t(yy) * w + xx) + c]);
                    }
                REQUIRE(out[3 * i + c] >= lo);
                REQUIRE(out[3 * i + c] <= hi);
            }
        }
    INFO("grey wall: red / green " << red / green);
    CHECK(red / green == Approx(1.0).epsilon(0.03));
}

TEST_CASE("Non-finite pixels and guides do not spread", "[denoise]") {
    Rendered r = render_cornell(4, 5);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    r.snap.rgb[3 * (10 * kW + 10)] = nan;
    r.snap.rgb[3 * (20 * kW + 5) + 1] = inf;
    r.snap.variance[12 * kW + 12] = inf;
    auto g = std::make_shared<AovImages>(r.snap.guide_images());
    g->albedo[3 * (3 * kW + 3)] = nan;
    g->normal[3 * (4 * kW + 4)] = inf;
    g->depth[5 * kW + 5] = nan;
    r.snap.guides = g;
    const std::vector<float> out = denoise(r.snap, DenoiseSettings{});
    for (float v : out) REQUIRE(std::isfinite(v));
    double sum = 0;
    for (float v : out) sum += double(v);
    CHECK(sum > 0.0);
}

TEST_CASE("A session refreshes the guides as the samples double and on its last pass", "[denoise][session]") {
    // Passes of 1, 2, 4, 8, 8, 8, 8 spp (39 in all): the snapshots between doublings share
    // their guides; the finished session's are of all 39 samples.
    SceneDesc desc = make_cornell_box();
    auto scene = test::bake_clean(desc, {});
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 39;
    rs.max_pass_spp = 8;
    RenderSession session(scene, Camera(desc.cameras.at(0), 16, 16), rs);
    session.run();
    const auto last = session.published();
    REQUIRE(last->guides);
    REQUIRE(last->min_spp == 39);
    // The final guides are the film's own of all samples: the same as a fresh Film::guides().
    Film film = session.take_film();
    const auto direct = film.guides();
    CHECK(last->guides->albedo == direct->albedo);
    CHECK(last->guides->depth == direct->depth);
    // A snapshot's copy shares its guides instead of copying them.
    const FilmSnapshot copy = *last;
    CHECK(copy.guides.get() == last->guides.get());
}

TEST_CASE("A kept denoiser reuses its guide planes only for the same guides and settings", "[denoise]") {
    // Two renders with different guides (other seeds: other sample positions on the edges),
    // and settings that change what the guide planes hold: each run of one kept Denoiser must
    // equal a fresh denoiser's output, whatever ran before it.
    const Rendered a = render_cornell(4, 1), b = render_cornell(4, 2);
    REQUIRE(a.snap.guides);
    REQUIRE(b.snap.guides);
    REQUIRE(a.snap.guides->normal != b.snap.guides->normal);
    DenoiseSettings plain, deep, flat, noisy;
    deep.sigma_depth = 4.0f;
    flat.demodulate = false;
    noisy.sigma_color = 1.0f;  // not in the guide planes: reused
    Denoiser kept;
    std::vector<float> out;
    const std::pair<const Rendered*, DenoiseSettings> runs[] = {
        {&a, plain}, {&a, noisy}, {&b, plain}, {&b, deep}, {&a, deep}, {&a, flat}, {&a, plain}, {&b, flat}};
    for (const auto& [r, s] : runs) {
        kept.run(r->snap, s, out);
        const std::vector<float> fresh = denoise(r->snap, s);
        REQUIRE(out == fresh);
    }
    // And the runs differ where the inputs do (the check above is not comparing constants).
    CHECK(denoise(a.snap, plain) != denoise(b.snap, plain));
    CHECK(denoise(a.snap, plain) != denoise(a.snap, deep));
}
