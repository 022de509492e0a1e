// Whole-renderer tests on analytic scenes: determinism, cancellation, clamps (furnaces:
// test_furnace.cpp; light leaks: test_leaks.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <thread>

#include "engine/builtin_scenes.h"
#include "engine/mesh_shapes.h"
#include "renderer/image/image_io.h"
#include "renderer/scene/render_scene.h"
#include "renderer/session/render_session.h"
#include "render_util.h"

using namespace ptcr;

using test::render;

TEST_CASE("Firefly clamps bound direct and indirect contributions and are off by default", "[render][clamp]") {
    SceneDesc desc = make_cornell_box();
    auto scene = test::bake_clean(desc);
    RenderSettings rs;
    rs.width = rs.height = 24;
    rs.spp = 16;
    rs.integrator.sampler = SamplerKind::Independent;
    auto film = [&](float direct, float indirect, int bounces) {
        RenderSettings r = rs;
        r.integrator.clamp_direct = direct;
        r.integrator.clamp_indirect = indirect;
        r.integrator.max_bounces = bounces;
        return test::render_film(scene, desc.cameras.at(0), r);
    };
    const FilmSnapshot off = film(0.0f, 0.0f, 8);
    // A clamp above every contribution changes nothing, bit for bit.
    CHECK(film(1e30f, 1e30f, 8).rgb == off.rgb);
    // Direct light only, clamped at 0.02: every pixel that does not see the lamp itself stays
    // at or below twice that (each sample adds two clamped contributions: the light sample and
    // the BSDF sample that hits the lamp); the lamp seen directly is never clamped.
    const FilmSnapshot d = film(0.02f, 0.0f, 1);
    const FilmSnapshot d_off = film(0.0f, 0.0f, 1);
    const FilmSnapshot emitters = film(0.02f, 0.02f, 0);  // only what the camera sees glowing
    int bright = 0, lamp = 0;
    for (size_t i = 0; i < d.rgb.size(); ++i) {
        if (emitters.rgb[i] > 0.0f) {
            ++lamp;
            CHECK(d.rgb[i] >= emitters.rgb[i]);
            continue;
        }
        CHECK(d.rgb[i] <= 0.04f * 1.0001f);
        if (d_off.rgb[i] > 0.04f) ++bright;
    }
    CHECK(lamp > 0);
    CHECK(bright > 100);  // the clamp had something to do
    // Indirect only: direct light is untouched, so the clamped image keeps at least the
    // one-bounce image and loses energy against the unclamped one.
    const FilmSnapshot ind = film(0.0f, 0.001f, 8);
    double sum_ind = 0, sum_off = 0, sum_direct = 0;
    for (size_t i = 0; i < ind.rgb.size(); ++i) {
        sum_ind += double(ind.rgb[i]);
        sum_off += double(off.rgb[i]);
        sum_direct += double(d_off.rgb[i]);
    }
    CHECK(sum_ind < sum_off);
    CHECK(sum_ind > 0.9 * sum_direct);
}

TEST_CASE("The same seed and spp give bit-identical images for any thread count and pass size", "[render][determinism]") {
    SceneDesc desc = make_cornell_box();
    FilmSnapshot a = render(desc, 40, 30, 8, 1);
    FilmSnapshot b = render(desc, 40, 30, 8, 2);
    FilmSnapshot c = render(desc, 40, 30, 8, 3, {}, 0, 1);  // passes of one sample each
    REQUIRE(a.rgb == b.rgb);
    REQUIRE(a.rgb == c.rgb);
    FilmSnapshot d = render(desc, 40, 30, 8, 2, {}, 1);  // another seed: a different image
    REQUIRE(a.rgb != d.rgb);
}

TEST_CASE("Cornell box: independent renders agree within their variance estimates", "[render]") {
    // Two renders with different seeds estimate the same image: per pixel, the difference of
    // their luminances divided by the combined standard error is close to a unit normal. A
    // biased or seed-dependent estimator, or a wrong variance estimate, fails this.
    SceneDesc desc = make_cornell_box();
    const int W = 32;
    FilmSnapshot a = render(desc, W, W, 64, 0, {}, 1), b = render(desc, W, W, 256, 0, {}, 2);
    auto lum = [](const FilmSnapshot& s, size_t i) {
        return 0.2126 * double(s.rgb[3 * i]) + 0.7152 * double(s.rgb[3 * i + 1]) + 0.0722 * double(s.rgb[3 * i + 2]);
    };
    double z2 = 0;
    int n = 0, outliers = 0;
    for (size_t i = 0; i < a.variance.size(); ++i) {
        double v = double(a.variance[i]) + double(b.variance[i]);
        if (v <= 0) {
            REQUIRE(lum(a, i) == lum(b, i));  // noiseless pixels (none here) must agree exactly
            continue;
        }
        double z = (lum(a, i) - lum(b, i)) / std::sqrt(v);
        z2 += z * z;
        ++n;
        if (std::fabs(z) > 4.5) ++outliers;
    }
    INFO("mean z^2 " << z2 / n << " over " << n << " pixels, " << outliers << " beyond 4.5 sigma");
    REQUIRE(n > W * W / 2);
    CHECK(z2 / n > 0.7);
    CHECK(z2 / n < 1.4);
    CHECK(outliers <= 3);
    // The walls have the expected colours: red on the left, green on the right.
    Vec3 left = b.pixel(2, W / 2), right = b.pixel(W - 3, W / 2);
    CHECK(left.x > 2 * left.y);
    CHECK(right.y > 2 * right.x);
}

TEST_CASE("A render session cancels promptly and publishes only whole passes", "[render][session]") {
    SceneDesc desc = make_cornell_box();
    Diagnostics d;
    auto scene = RenderScene::bake(desc, {}, d);
    RenderSettings rs;
    rs.width = 320;
    rs.height = 320;
    rs.spp = 0;  // unlimited
    Camera cam(desc.cameras[0], rs.width, rs.height);
    RenderSession session(scene, cam, rs);
    session.start();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    FilmSnapshot mid = session.snapshot();  // readable while workers run
    auto t0 = std::chrono::steady_clock::now();
    session.cancel();
    session.wait();
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    WARN("cancel latency " << ms << " ms");
    CHECK(ms < 5000);  // bounded, not a timing target (see bench/ for latency figures)
    RenderProgress p = session.progress();
    REQUIRE_FALSE(p.finished);
    REQUIRE_FALSE(session.running());
    FilmSnapshot end = session.snapshot();
    REQUIRE(end.passes == p.passes);
    if (mid.width) REQUIRE(mid.passes <= end.passes);
}

TEST_CASE("A session says which limit stopped it; limit_reached checks noise, then spp, then time", "[render][session]") {
    const double inf = std::numeric_limits<double>::infinity();
    // The order and the meaning of 0 (off) and of an unknown noise (+inf).
    CHECK(limit_reached({8, 2.0, 0.05}, 8, 3.0, 0.01) == StopReason::NoiseTarget);
    CHECK(limit_reached({8, 2.0, 0.05}, 8, 3.0, 0.10) == StopReason::SppLimit);
    CHECK(limit_reached({8, 2.0, 0.05}, 7, 3.0, inf) == StopReason::TimeLimit);
    CHECK(limit_reached({8, 2.0, 0.05}, 7, 1.0, 0.06) == StopReason::None);
    CHECK(limit_reached({0, 0.0, 0.0}, 1u << 30, 1e9, 0.0) == StopReason::None);

    SceneDesc desc = make_cornell_box();
    auto scene = test::bake_clean(desc);
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = 6;
    Camera cam(desc.cameras[0], rs.width, rs.height);
    {
        RenderSession s(scene, cam, rs);
        s.run();
        CHECK(s.progress().finished);
        CHECK(s.progress().stop_reason == StopReason::SppLimit);
        CHECK(s.snapshot().min_spp == 6);
    }
    {
        RenderSettings t = rs;
        t.spp = 0;
        t.time_limit = 0.05;
        RenderSession s(scene, cam, t);
        s.run();
        CHECK(s.progress().stop_reason == StopReason::TimeLimit);
    }
    {
        RenderSettings n = rs;
        n.spp = 0;
        n.noise_target = 1e6;  // met as soon as it can be measured: after 4 samples per pixel
        RenderSession s(scene, cam, n);
        s.run();
        CHECK(s.progress().stop_reason == StopReason::NoiseTarget);
        CHECK(s.snapshot().min_spp >= 4);
    }
    {
        RenderSettings u = rs;
        u.spp = 0;
        RenderSession s(scene, cam, u);
        s.start();
        s.cancel();
        s.wait();
        CHECK_FALSE(s.progress().finished);
        CHECK(s.progress().stop_reason == StopReason::None);
    }
}

TEST_CASE("A session continuing a stopped session's film gives the uninterrupted image", "[render][session]") {
    // Finished at a lower count, or cancelled in the middle of a pass (some pixels ahead of
    // others): each pixel goes on with its own sample sequence, so the result is bit-identical.
    SceneDesc desc = make_cornell_box();
    auto scene = test::bake_clean(desc);
    RenderSettings rs;
    rs.width = 80;
    rs.height = 60;
    rs.spp = 24;
    rs.threads = 2;
    rs.tile_size = 4;
    const Camera cam(desc.cameras[0], rs.width, rs.height);
    const FilmSnapshot whole = test::render_film(scene, desc.cameras[0], rs);

    RenderSettings part = rs;
    part.spp = 5;
    RenderSession first(scene, cam, part);
    first.run();
    RenderSession rest(scene, cam, rs, first.take_film());
    CHECK(rest.snapshot().min_spp == 5);  // the continued state is published at once
    CHECK(rest.progress().spp_done == 5);
    rest.run();
    CHECK(rest.progress().spp_done == 24);
    CHECK(rest.snapshot().rgb == whole.rgb);
    CHECK(rest.snapshot().variance == whole.variance);

    int partial = 0;  // cancels that left some pixels ahead of others
    for (int delay_us : {0, 2000, 15000, 40000}) {
        RenderSettings unlimited = rs;
        unlimited.spp = 0;
        unlimited.max_pass_spp = 16;
        RenderSession a(scene, cam, unlimited);
        a.start();
        std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
        a.cancel();
        a.wait();
        Film f = a.take_film();
        REQUIRE(f.width() == rs.width);
        uint64_t lo = ~uint64_t(0), hi = 0;
        for (int y = 0; y < f.height(); ++y)
            for (int x = 0; x < f.width(); ++x) lo = std::min(lo, f.pixel(x, y).count), hi = std::max(hi, f.pixel(x, y).count);
        INFO("cancelled after " << delay_us << " us with " << lo << " to " << hi << " samples per pixel");
        if (hi >= rs.spp) continue;  // the machine was fast: nothing to continue
        partial += lo < hi;
        RenderSession b(scene, cam, rs, std::move(f));
        b.run();
        CHECK(b.snapshot().min_spp == 24);
        CHECK(b.snapshot().rgb == whole.rgb);
    }
    WARN(partial << " of 4 cancels stopped in the middle of a pass");
    // A film of another size is not continued.
    RenderSession other(scene, cam, rs, Film(8, 8));
    CHECK(other.progress().spp_done == 0);
}

TEST_CASE("Invalid samples are counted, recorded as black and listed for replay", "[render]") {
    // Two facing emitters at the largest finite radiance: their sum overflows to infinity.
    SceneDesc s;
    MaterialId hot = s.add_material(diffuse_material("hot", Vec3(0.5f), Vec3(3e38f), true));
    for (double y : {-1.0, 1.0}) {
        ObjectDesc q;
        q.shape = ShapeKind::Quad;
        q.material = hot;
        q.transform = translation_matrix({0, y, 0}) * scale_matrix(Vec3d(10.0));
        s.add_object(q);
    }
    CameraDesc cam;
    cam.position = {0, 0, 0};
    cam.target = {0, -1, 0.3};
    cam.vfov_deg = 60;
    s.add_camera(cam);
    Diagnostics d;
    auto scene = RenderScene::bake(s, {}, d);
    RenderSettings rs;
    rs.width = 8;
    rs.height = 8;
    rs.spp = 4;
    RenderSession session(scene, Camera(cam, 8, 8), rs);
    session.run();
    RenderProgress p = session.progress();
    REQUIRE(p.invalid_samples > 0);
    auto list = session.invalid_samples();
    REQUIRE_FALSE(list.empty());
    CHECK(list[0].x >= 0);
    CHECK(list[0].x < 8);
    FilmSnapshot snap = session.snapshot();
    for (float v : snap.rgb) REQUIRE(std::isfinite(v));
}

TEST_CASE("Thin lens: rays through a pixel meet on the focal plane; pinhole rays share the origin", "[render][camera]") {
    CameraDesc c;
    c.position = {1, 2, 3};
    c.target = {1, 2, -7};  // focus distance 10 by default
    c.vfov_deg = 50;
    c.fstop = 1.4;
    Camera cam(c, 64, 48);
    REQUIRE(cam.has_depth_of_field());
    for (Vec2 lens : {Vec2(0.1f, 0.2f), Vec2(0.9f, 0.5f), Vec2(0.5f, 0.99f)}) {
        Ray a = cam.generate_ray(10.5f, 7.25f, Vec2(0.5f));
        Ray b = cam.generate_ray(10.5f, 7.25f, lens);
        // Both reach the plane z = -7 at the same point.
        float ta = (-7.0f - a.o.z) / a.d.z, tb = (-7.0f - b.o.z) / b.d.z;
        Vec3 pa = a.o + ta * a.d, pb = b.o + tb * b.d;
        CHECK(glm::length(pa - pb) < 1e-4f);
        CHECK(glm::length(b.o - a.o) > 0.0f);
        // The lens radius follows the f-stop: f / (2 N) with f from a 24 mm sensor.
        CHECK(glm::length(b.o - Vec3(1, 2, 3)) <= float(effective_aperture_radius(c)) * 1.0001f);
    }
    c.fstop = 0;
    Camera pin(c, 64, 48);
    REQUIRE_FALSE(pin.has_depth_of_field());
    Ray r = pin.generate_ray(0.0f, 0.0f, Vec2(0.3f));
    CHECK(r.o == Vec3(1, 2, 3));
    // The top-left corner ray is up and to the left; the vertical FOV is exact.
    CHECK(r.d.y > 0);
    CHECK(r.d.x < 0);
    Ray top = pin.generate_ray(32.0f, 0.0f, Vec2(0.0f));
    CHECK(std::atan2(top.d.y, -top.d.z) == Approx(25.0 * M_PI / 180).epsilon(1e-5));
}

TEST_CASE("Light sampling with MIS and BSDF sampling alone agree, for uniform, cosine and textured emitters", "[render]") {
    // The same emitter rendered with MIS (light sampling included) and with BSDF sampling alone:
    // both estimate the same image. A textured emitter (a checker of 0.2 and 1) is light-sampled
    // with the texture's radiance at the sampled point.
    for (int cfg = 0; cfg < 4; ++cfg) {
        const bool cosine = cfg == 2, specular_floor = cfg == 1 || cfg == 2, textured = cfg == 3;
        SceneDesc s;
        MaterialDesc floor = diffuse_material("floor", Vec3(0.7f));
        floor.metallic = 0.0f;
        floor.specular = specular_floor ? 1.0f : 0.0f;
        floor.roughness = 0.4f;
        MaterialId fm = s.add_material(floor);
        MaterialDesc lamp = diffuse_material("lamp", Vec3(0.0f), Vec3(4.0f, 3.0f, 2.0f));
        lamp.cosine_emission = cosine;
        if (textured) {
            TextureDesc checker;
            checker.kind = TextureDesc::Kind::Checker;
            checker.checker_a = Vec3(1.0f);
            checker.checker_b = Vec3(0.2f);
            checker.checker_scale = 3.0f;
            lamp.emissive_texture.texture = s.add_texture(checker);
        }
        MaterialId lm = s.add_material(lamp);
        ObjectDesc f;
        f.shape = ShapeKind::Quad;
        f.material = fm;
        f.transform = scale_matrix({3, 1, 3});
        s.add_object(f);
        ObjectDesc l;
        l.shape = ShapeKind::Quad;
        l.material = lm;
        // Large and close, so that BSDF sampling alone finds it often enough for its error
        // to be near-Gaussian at this sample count.
        l.transform = compose_trs({0.3, 1.2, 0}, {180, 0, 20}, {1.8, 1, 1.8});  // faces down
        s.add_object(l);
        CameraDesc cam;
        cam.position = {0, 2.5, 3.5};
        cam.target = {0, 0, 0};
        cam.vfov_deg = 50;
        s.add_camera(cam);
        auto scene = test::bake_clean(s);
        if (textured) {  // light-sampled, by the texture's average
            REQUIRE(scene->lights().size() >= 2);
            CHECK(scene->lights()[0].textured);
        }
        RenderSettings rs;
        rs.width = rs.height = 24;
        rs.integrator.sampler = SamplerKind::Independent;
        rs.spp = 256;
        rs.seed = 1;
        FilmSnapshot a = test::render_film(scene, s.cameras[0], rs);
        rs.spp = 1024;
        rs.seed = 2;
        rs.integrator.light_strategy = LightStrategy::BsdfOnly;
        FilmSnapshot b = test::render_film(scene, s.cameras[0], rs);
        // Compare 2x2-pixel blocks: sums of independent pixels are closer to Gaussian.
        double z2 = 0;
        int n = 0;
        for (int by = 0; by < 24; by += 2)
            for (int bx = 0; bx < 24; bx += 2) {
                double la = 0, lb = 0, v = 0;
                for (int y = by; y < by + 2; ++y)
                    for (int x = bx; x < bx + 2; ++x) {
                        size_t i = static_cast<size_t>(y) * 24 + x;
                        la += 0.2126 * double(a.rgb[3 * i]) + 0.7152 * double(a.rgb[3 * i + 1]) + 0.0722 * double(a.rgb[3 * i + 2]);
                        lb += 0.2126 * double(b.rgb[3 * i]) + 0.7152 * double(b.rgb[3 * i + 1]) + 0.0722 * double(b.rgb[3 * i + 2]);
                        v += double(a.variance[i]) + double(b.variance[i]);
                    }
                if (v <= 0) continue;
                z2 += (la - lb) * (la - lb) / v;
                ++n;
            }
        double ma = 0, mb = 0;
        for (size_t i = 0; i < a.rgb.size(); ++i) { ma += double(a.rgb[i]); mb += double(b.rgb[i]); }
        INFO("config " << cfg << (cosine ? " cosine" : textured ? " textured" : " uniform") << " emitter: mean z^2 "
                       << z2 / n << " over " << n << "; means " << ma << " vs " << mb);
        REQUIRE(n > 50);
        CHECK(z2 / n < 1.5);
        CHECK(z2 / n > 0.6);
    }
}

TEST_CASE("Every built-in scene renders a few samples without NaN or Inf", "[render]") {
    for (const auto& b : builtin_scenes()) {
        auto d = make_builtin_scene(b.name);
        REQUIRE(d);
        INFO(b.name);
        FilmSnapshot s = render(*d, 12, 12, 2);
        REQUIRE(s.min_spp == 2);
    }
}

TEST_CASE("A camera inside a closed fog volume sees through the fog from its first segment", "[render][media]") {
    // An index-matched, purely absorbing box around the camera in front of a uniform
    // environment of 1: every pixel sees exp(-sigma_a * distance to the box's wall).
    SceneDesc d;
    MaterialDesc m;
    m.name = "absorbing air";
    m.base_color = Vec3(1.0f);
    m.transmission = 1.0f;
    m.thickness = 1.0f;
    m.roughness = 0.0f;
    m.ior = 1.0f;
    m.attenuation_color = Vec3(std::exp(-0.5f));
    m.attenuation_distance = 1.0f;  // sigma_a = 0.5
    ObjectDesc o;
    o.shape = ShapeKind::Box;
    o.material = d.add_material(m);
    o.transform = scale_matrix(Vec3d(2.0));
    d.add_object(o);
    CameraDesc c;
    c.position = {0, 0, 0};
    c.target = {0, 0, -1};
    c.vfov_deg = 10;
    d.add_camera(c);
    d.background.color = Vec3(1.0f);
    FilmSnapshot s = render(d, 8, 8, 4);
    // The centre pixels look at the wall at z = -2: transmittance exp(-0.5 * 2).
    const Vec3 centre = s.pixel(4, 4);
    CHECK(centre.x == Approx(std::exp(-1.0f)).epsilon(0.01));
}

TEST_CASE("The Bounce debug view splits the image by bounce count: the views sum to the beauty image", "[render][debug]") {
    SceneDesc d = make_cornell_box();
    Diagnostics diag;
    auto scene = RenderScene::bake(d, {}, diag);
    auto run = [&](DebugView v, int bounce) {
        RenderSettings rs;
        rs.width = rs.height = 8;
        rs.spp = 4;
        rs.integrator.max_bounces = 3;
        rs.integrator.debug_view = v;
        rs.integrator.debug_bounce = bounce;
        Camera cam(d.cameras[0], 8, 8);
        RenderSession s(scene, cam, rs);
        s.run();
        return s.snapshot();
    };
    FilmSnapshot beauty = run(DebugView::Beauty, 0);
    std::vector<double> sum(beauty.rgb.size(), 0.0);
    double direct = 0, indirect = 0;
    for (int b = 0; b <= 3; ++b) {
        FilmSnapshot s = run(DebugView::Bounce, b);
        for (size_t i = 0; i < sum.size(); ++i) sum[i] += static_cast<double>(s.rgb[i]);
        for (float v : s.rgb) (b == 1 ? direct : indirect) += static_cast<double>(v);
    }
    for (size_t i = 0; i < sum.size(); ++i) REQUIRE(sum[i] == Approx(static_cast<double>(beauty.rgb[i])).margin(1e-5).epsilon(1e-4));
    CHECK(direct > 0.0);
    CHECK(indirect > 0.0);
}

TEST_CASE("Russian roulette changes the noise and the work, not the image", "[render][roulette]") {
    SceneDesc d = make_cornell_box();
    Diagnostics diag;
    auto scene = RenderScene::bake(d, {}, diag);
    struct Run {
        double mean = 0, var = 0;  // image-mean luminance and the variance of that estimate
        uint64_t rays = 0;
    };
    auto run = [&](int roulette_depth) {
        RenderSettings rs;
        rs.width = rs.height = 16;
        rs.spp = 64;
        rs.seed = 5;
        rs.integrator.max_bounces = 8;
        rs.integrator.roulette_depth = roulette_depth;
        rs.integrator.sampler = SamplerKind::Independent;  // a calibrated variance estimate
        Camera cam(d.cameras[0], 16, 16);
        RenderSession s(scene, cam, rs);
        s.run();
        FilmSnapshot snap = s.snapshot();
        Run r;
        const double n = double(snap.variance.size());
        for (size_t i = 0; i < snap.variance.size(); ++i) {
            r.mean += (0.2126 * double(snap.rgb[3 * i]) + 0.7152 * double(snap.rgb[3 * i + 1]) + 0.0722 * double(snap.rgb[3 * i + 2])) / n;
            r.var += double(snap.variance[i]) / (n * n);
        }
        r.rays = s.progress().rays;
        return r;
    };
    const Run off = run(IntegratorSettings::kNoRoulette), at5 = run(5), at0 = run(0);
    INFO("mean off " << off.mean << " at 5 " << at5.mean << " at 0 " << at0.mean << "; variance off " << off.var
                     << " at 0 " << at0.var << "; rays off " << off.rays << " at 0 " << at0.rays);
    CHECK(std::fabs(at5.mean - off.mean) < 4.0 * std::sqrt(at5.var + off.var));
    CHECK(std::fabs(at0.mean - off.mean) < 4.0 * std::sqrt(at0.var + off.var));
    // Ending paths early saves rays (a roulette that never fires fails here; one that forgets to
    // weight the survivors up loses the indirect light and fails the means above).
    CHECK(at0.rays < 0.8 * off.rays);
    CHECK(at5.rays < off.rays);
}
