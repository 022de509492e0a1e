// Whole-renderer tests of the new lights on analytic scenes: a constant environment map
// equals the constant background, a furnace under a map, point / spot / directional / sun
// irradiance on a diffuse plane against the closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "engine/builtin_scenes.h"
#include "renderer/integrator/camera.h"
#include "renderer/lights/environment.h"
#include "renderer/lights/punctual.h"
#include "renderer/scene/render_scene.h"
#include "renderer/session/render_session.h"
#include "render_util.h"

using namespace ptcr;

namespace {

FilmSnapshot render(const SceneDesc& desc, int w, int h, uint64_t spp, int max_bounces = 16,
                    BakeOptions bake = {}, uint64_t seed = 0) {
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.spp = spp;
    rs.seed = seed;
    rs.integrator.max_bounces = max_bounces;
    return test::render_film(test::bake_clean(desc, bake), desc.cameras.at(0), rs);
}

ImageId constant_image(SceneDesc& s, Vec3 c, int w = 16, int h = 8) {
    Image img;
    img.name = "constant";
    img.width = w;
    img.height = h;
    img.channels = 3;
    for (int i = 0; i < w * h; ++i) img.f32.insert(img.f32.end(), {c.x, c.y, c.z});
    return s.add_image(img);
}

void use_map(SceneDesc& s, ImageId img) {
    s.background.kind = BackgroundDesc::Kind::Map;
    s.background.image = img;
    s.background.color = Vec3(1.0f);
}

// A diffuse plane of albedo 1 (y = 0, 20 x 20) seen from straight above.
SceneDesc plane_scene(float cam_height = 3.0f) {
    SceneDesc s;
    MaterialId white = s.add_material(diffuse_material("white", Vec3(1.0f)));
    ObjectDesc q;
    q.shape = ShapeKind::Quad;
    q.material = white;
    q.transform = scale_matrix(Vec3d(10.0));
    s.add_object(q);
    CameraDesc c;
    c.position = {0, cam_height, 0};
    c.target = {0, 0, 0};
    c.up = {0, 0, -1};
    c.vfov_deg = 60;
    s.add_camera(c);
    return s;
}

// Expected values: `radiance(p)` on the plane averaged over the footprint of each block of
// 4 x 4 pixels (pixel jitter is the only noise; blocks average most of it away).
void check_plane(const SceneDesc& s, const FilmSnapshot& f, const std::function<float(const Vec3&)>& radiance,
                 float rel_tol, float abs_tol = 1e-5f) {
    Camera cam(s.cameras[0], f.width, f.height);
    const int B = 4, k = 4;
    int checked = 0;
    for (int by = 0; by + B <= f.height; by += B)
        for (int bx = 0; bx + B <= f.width; bx += B) {
            double sum = 0, got = 0;
            for (int y = by; y < by + B; ++y)
                for (int x = bx; x < bx + B; ++x) {
                    got += double(f.pixel(x, y).y);
                    for (int a = 0; a < k; ++a)
                        for (int b = 0; b < k; ++b) {
                            Ray r = cam.generate_ray(x + (a + 0.5f) / k, y + (b + 0.5f) / k, Vec2(0.5f));
                            float t = -r.o.y / r.d.y;
                            sum += double(radiance(r.o + t * r.d));
                        }
                }
            float expect = float(sum / (k * k * B * B)), g = float(got / (B * B));
            INFO("block at " << bx << "," << by << " got " << g << " expected " << expect);
            REQUIRE(std::fabs(g - expect) <= rel_tol * expect + abs_tol);
            ++checked;
        }
    CHECK(checked == (f.width / B) * (f.height / B));
}

}  // namespace

TEST_CASE("A constant environment map renders like the same constant background (z-test per block)", "[render][lights]") {
    SceneDesc s;
    MaterialId grey = s.add_material(diffuse_material("grey", Vec3(0.5f)));
    MaterialId red = s.add_material(diffuse_material("red", Vec3(0.7f, 0.2f, 0.2f)));
    ObjectDesc ground;
    ground.shape = ShapeKind::Quad;
    ground.material = grey;
    ground.transform = translation_matrix({0, -1, 0}) * scale_matrix(Vec3d(3.0));
    s.add_object(ground);
    ObjectDesc ball;
    ball.shape = ShapeKind::Sphere;
    ball.material = red;
    s.add_object(ball);
    CameraDesc c;
    c.position = {0, 1.5, 4.5};
    c.target = {0, -0.3, 0};
    c.vfov_deg = 40;
    s.add_camera(c);
    const Vec3 col(0.6f, 0.7f, 0.8f);
    SceneDesc a = s;
    use_map(a, constant_image(a, col));
    SceneDesc b = s;
    b.background.color = col;
    const int W = 32, B = 8;
    FilmSnapshot fa = render(a, W, W, 64, 16, {}, 1), fb = render(b, W, W, 64, 16, {}, 2);
    int worst_block = -1;
    double worst = 0;
    for (int by = 0; by < W / B; ++by)
        for (int bx = 0; bx < W / B; ++bx) {
            double ma = 0, mb = 0, va = 0, vb = 0;
            for (int y = by * B; y < (by + 1) * B; ++y)
                for (int x = bx * B; x < (bx + 1) * B; ++x) {
                    ma += double(luminance(fa.pixel(x, y)));
                    mb += double(luminance(fb.pixel(x, y)));
                    va += double(fa.variance[size_t(y) * W + size_t(x)]);
                    vb += double(fb.variance[size_t(y) * W + size_t(x)]);
                }
            const double n = B * B;
            double z = (ma / n - mb / n) / std::sqrt((va + vb) / (n * n) + 1e-12);
            if (std::fabs(z) > worst) { worst = std::fabs(z); worst_block = by * (W / B) + bx; }
        }
    INFO("worst |z| " << worst << " in block " << worst_block);
    CHECK(worst < 4.0);
}

TEST_CASE("Furnace under a constant environment map: albedo 1 renders the map's radiance", "[render][furnace][lights]") {
    SceneDesc s = make_furnace_scene(1.0f);
    s.background.color = Vec3(0.0f);
    use_map(s, constant_image(s, Vec3(1.0f)));
    s.background.color = Vec3(1.0f);
    s.background.intensity = 2.0f;
    FilmSnapshot f = render(s, 24, 24, 64);
    double sum = 0, var = 0;
    for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
            sum += double(f.pixel(x, y).y);
            var += double(f.variance[size_t(y) * 24 + size_t(x)]);
        }
    double mean = sum / (24 * 24), sigma = std::sqrt(var) / (24 * 24);
    INFO("mean " << mean << " sigma " << sigma);
    CHECK(std::fabs(mean - 2.0) < 4 * sigma + 1e-4);
    CHECK(sigma < 0.02);
}

TEST_CASE("Point light: radiance of a diffuse plane is I cos / (pi d^2)", "[render][lights]") {
    SceneDesc s = plane_scene();
    LightDesc l;
    l.kind = LightDesc::Kind::Point;
    l.intensity = 5.0f;
    const float h = 1.0f;
    l.transform = translation_matrix({0.3, h, -0.2});
    s.lights.push_back(l);
    FilmSnapshot f = render(s, 48, 48, 16, 1);  // pixel jitter is the only noise
    check_plane(s, f, [&](const Vec3& p) {
        Vec3 d = Vec3(0.3f, h, -0.2f) - p;
        float r = glm::length(d);
        return 5.0f * (h / r) / (r * r) * kInvPi;
    }, 0.01f);
}

TEST_CASE("Spot light: KHR_lights_punctual falloff, in the formula and in the image", "[render][lights]") {
    LightDesc d;
    d.kind = LightDesc::Kind::Spot;
    d.inner_cone = 0.3f;
    d.outer_cone = 0.6f;
    d.transform = translation_matrix({0, 1, 0}) * rotation_matrix({1, 0, 0}, -90.0);  // -Z -> down
    auto p = PunctualLight::from_desc(d);
    REQUIRE(p);
    CHECK(glm::length(p->direction - Vec3(0, -1, 0)) < 1e-6f);
    // The KHR reference: scale = 1 / max(0.001, cos(inner) - cos(outer)), offset = -cos(outer) scale.
    for (float ang = 0.0f; ang < 0.8f; ang += 0.01f) {
        float cd = std::cos(ang);
        float scale = 1.0f / std::max(0.001f, std::cos(0.3f) - std::cos(0.6f));
        float a = std::clamp(cd * scale - std::cos(0.6f) * scale, 0.0f, 1.0f);
        REQUIRE(p->spot_falloff(cd) == Approx(a * a).margin(1e-6));
    }
    CHECK(p->spot_falloff(std::cos(0.2f)) == 1.0f);
    CHECK(p->spot_falloff(std::cos(0.65f)) == 0.0f);
    // Range window (Sample Viewer): 1 - (d / range)^4, clamped, over d^2.
    PunctualLight q = *p;
    q.range = 2.0f;
    CHECK(q.distance_falloff(1.0f) == Approx(1.0f - 1.0f / 16.0f));
    CHECK(q.distance_falloff(2.5f) == 0.0f);
    SceneDesc s = plane_scene();
    d.intensity = 4.0f;
    s.lights.push_back(d);
    FilmSnapshot f = render(s, 48, 48, 16, 1);
    check_plane(s, f, [&](const Vec3& x) {
        Vec3 v = Vec3(0, 1, 0) - x;
        float r = glm::length(v);
        return 4.0f * p->spot_falloff(glm::dot(p->direction, -v / r)) * (1.0f / r) / (r * r) * kInvPi;
    }, 0.02f, 0.005f * 4.0f * kInvPi);  // plus 0.5 % of the peak where the cone edge is steep
}

TEST_CASE("Directional light and sun: a diffuse plane of albedo 1 has radiance E cos / pi", "[render][lights]") {
    const float elev = 40.0f, E = 2.5f;
    const float expect = E * std::sin(glm::radians(elev)) * kInvPi;
    {  // A glTF directional light pointing down the sun's direction.
        SceneDesc s = plane_scene();
        LightDesc l;
        l.kind = LightDesc::Kind::Directional;
        l.intensity = E;
        l.transform = rotation_matrix({1, 0, 0}, -double(elev));  // -Z tilted down by elev
        s.lights.push_back(l);
        FilmSnapshot f = render(s, 16, 16, 2, 1);
        check_plane(s, f, [&](const Vec3&) { return expect; }, 1e-4f);
    }
    const float diameters[] = {0.0f, 0.53f, 30.0f};
    for (float diam : diameters) {
        SceneDesc s = plane_scene();
        s.sun.enabled = true;
        s.sun.elevation_deg = elev;
        s.sun.azimuth_deg = 70.0f;
        s.sun.irradiance = E;
        s.sun.angular_diameter_deg = diam;
        FilmSnapshot f = render(s, 16, 16, diam == 0.0f ? 2 : 64, 1);
        double sum = 0, var = 0;
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) {
                sum += double(f.pixel(x, y).y);
                var += double(f.variance[size_t(y) * 16 + size_t(x)]);
            }
        double mean = sum / 256, sigma = std::sqrt(var) / 256;
        INFO("diameter " << diam << ": mean " << mean << " expected " << expect << " sigma " << sigma);
        CHECK(std::fabs(mean - double(expect)) < 4 * sigma + 1e-5 * double(expect));
    }
}

TEST_CASE("Sky scenes render without NaN; a sun below the horizon is off; the sky lights the ground", "[render][lights][sky]") {
    SceneDesc s = plane_scene();
    s.background.kind = BackgroundDesc::Kind::Sky;
    s.background.color = Vec3(1.0f);
    s.sun.enabled = true;
    s.sun.elevation_deg = -5.0f;
    Diagnostics d;
    auto below = RenderScene::bake(s, {}, d);
    CHECK_FALSE(below->effects().has(Effect::Sun));
    CHECK(below->effects().has(Effect::Sky));
    s.sun.elevation_deg = 30.0f;
    FilmSnapshot f = render(s, 16, 16, 16);
    double mean = 0;
    for (float v : f.rgb) mean += double(v);
    CHECK(mean > 0.0);
}

TEST_CASE("MIS with a non-uniform map and a sun: a diffuse plane gets (1/pi) * integral of L cos", "[render][lights]") {
    // A map with a hot spot above the plane and a dim gradient, rotated, plus a 5-degree sun:
    // light sampling and BSDF sampling both find both lights; any error in a pdf or a MIS
    // weight biases the mean.
    SceneDesc s = plane_scene();
    Image img;
    img.width = 32;
    img.height = 16;
    img.channels = 3;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 32; ++x) {
            Vec3 c(0.1f + 0.02f * float(x), 0.2f, 0.05f * float(16 - y));
            if (x >= 20 && x < 22 && y >= 3 && y < 5) c = Vec3(80.0f, 60.0f, 40.0f);
            img.f32.insert(img.f32.end(), {c.x, c.y, c.z});
        }
    use_map(s, s.add_image(img));
    s.background.rotation_deg = 30.0f;
    s.sun.enabled = true;
    s.sun.elevation_deg = 50.0f;
    s.sun.azimuth_deg = -100.0f;
    s.sun.angular_diameter_deg = 5.0f;
    s.sun.irradiance = 1.5f;
    Diagnostics d;
    auto scene = RenderScene::bake(s, {}, d);
    const EnvironmentMap& env = *scene->lighting().env;
    // (1/pi) * integral over the upper hemisphere of L cos, by quadrature of the bilinear map.
    double e = 0;
    const int nt = 512, np = 1024;
    for (int i = 0; i < nt; ++i)
        for (int j = 0; j < np; ++j) {
            double th = (i + 0.5) / nt * M_PI / 2, ph = (j + 0.5) / np * 2 * M_PI;
            Vec3 w(float(std::sin(th) * std::cos(ph)), float(std::cos(th)), float(std::sin(th) * std::sin(ph)));
            e += double(env.eval(w).y) * std::cos(th) * std::sin(th);
        }
    e *= (M_PI / 2 / nt) * (2 * M_PI / np);
    const double expect = (e + 1.5 * std::sin(glm::radians(50.0))) / M_PI;
    FilmSnapshot f = render(s, 16, 16, 256, 1);
    double sum = 0, var = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            sum += double(f.pixel(x, y).y);
            var += double(f.variance[size_t(y) * 16 + size_t(x)]);
        }
    // Luminance variance stands in for the green channel's (same order of magnitude).
    double mean = sum / 256, sigma = std::sqrt(var) / 256;
    INFO("mean " << mean << " expected " << expect << " sigma " << sigma);
    CHECK(std::fabs(mean - expect) < 5 * sigma + 1e-4 * expect);
    CHECK(sigma < 0.02 * expect);
}
