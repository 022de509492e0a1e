// Lights in scene files: the native format's background and sun (with a procedurally written
// HDR map), missing or corrupt maps (warning and a constant fallback, never a crash), glTF
// punctual lights reaching the renderer.
#include <catch2/catch.hpp>
#include <stb_image_write.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/loaders/native_scene.h"
#include "engine/loaders/scn_loader.h"
#include "engine/scene_loader.h"
#include "renderer/scene/render_scene.h"

using namespace ptcr;
namespace fs = std::filesystem;

namespace {
struct Dir {
    fs::path path;
    Dir() {
        static int counter = 0;
        path = fs::temp_directory_path() / ("ptcr_lights_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        fs::remove_all(path);
        fs::create_directories(path / "maps");
    }
    ~Dir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(path / name, std::ios::binary) << text;
        return (path / name).string();
    }
};

bool has_warning(const Diagnostics& d, const std::string& part) {
    for (const auto& x : d.all())
        if (x.severity == Severity::Warning && x.message.find(part) != std::string::npos) return true;
    return false;
}

const char* kSceneHead = R"({"ptcr": 1, "name": "t", "objects": [{"shape": "sphere"}],)";
}  // namespace

TEST_CASE("Native scene: a map background loads its HDR relative to the file and round-trips", "[lights][native]") {
    Dir dir;
    // A procedural 16 x 8 HDR: brighter towards the top.
    std::vector<float> px;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) px.insert(px.end(), {1.0f + float(8 - y), 0.5f, float(x) / 16.0f});
    std::string hdr = (dir.path / "maps" / "sky.hdr").string();
    REQUIRE(stbi_write_hdr(hdr.c_str(), 16, 8, 3, px.data()));
    std::string scene = dir.write("a.json", std::string(kSceneHead) + R"(
      "background": {"kind": "map", "path": "maps/sky.hdr", "intensity": 2, "rotation_deg": 30},
      "sun": {"elevation_deg": 20, "azimuth_deg": 45, "angular_diameter_deg": 1, "irradiance": 4, "from_sky": false}})");
    LoadResult r = load_native_scene(scene);
    REQUIRE(r.scene);
    const SceneDesc& s = *r.scene;
    REQUIRE(s.background.kind == BackgroundDesc::Kind::Map);
    REQUIRE(s.background.image == int(s.images.size()) - 1);
    CHECK(s.images.back().width == 16);
    CHECK(s.background.color == Vec3(1.0f));
    CHECK(s.background.intensity == 2.0f);
    CHECK(s.background.rotation_deg == 30.0f);
    CHECK(s.sun.enabled);
    CHECK(s.sun.irradiance == 4.0f);
    CHECK_FALSE(s.sun.from_sky);
    Diagnostics d;
    auto rs = RenderScene::bake(s, {}, d);
    CHECK(rs->effects().has(Effect::EnvironmentMap));
    CHECK(rs->effects().has(Effect::Sun));
    CHECK(rs->lighting().env_light >= 0);
    CHECK(rs->lighting().sun->irradiance() == Vec3(4.0f));
    // Saved elsewhere: the path is rewritten relative to the new file; no image entry is added.
    fs::create_directories(dir.path / "sub");
    std::string out = (dir.path / "sub" / "b.json").string();
    REQUIRE_FALSE(save_native_scene(s, out));
    std::ifstream in(out);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(text.find("../maps/sky.hdr") != std::string::npos);
    LoadResult r2 = load_native_scene(out);
    REQUIRE(r2.scene);
    CHECK(r2.scene->images.size() == s.images.size());
    CHECK(r2.scene->background.kind == BackgroundDesc::Kind::Map);
    CHECK(r2.scene->sun.elevation_deg == 20.0f);
    CHECK(r2.scene->sun.angular_diameter_deg == 1.0f);
}

TEST_CASE("Native scene: missing or corrupt maps warn with the path and fall back to a constant", "[lights][native][malformed]") {
    Dir dir;
    dir.write("broken.hdr", "#?RADIANCE\nthis is not an image");
    const char* paths[] = {"nope.hdr", "broken.hdr"};
    for (const char* p : paths) {
        std::string scene = dir.write("m.json", std::string(kSceneHead) + R"("background": {"kind": "map", "path": ")" + p +
                                                    R"(", "color": [0.5, 0.5, 0.5], "intensity": 2}})");
        LoadResult r = load_native_scene(scene);
        REQUIRE(r.scene);
        INFO(p);
        CHECK(has_warning(r.diagnostics, p));
        CHECK(r.scene->background.kind == BackgroundDesc::Kind::Constant);
        CHECK(r.scene->background.color == Vec3(1.0f));
        Diagnostics d;
        auto rs = RenderScene::bake(*r.scene, {}, d);
        CHECK(rs->background() == Vec3(1.0f));
    }
    // A Map whose image index is bad (a programmatic scene) warns at bake and falls back.
    SceneDesc s;
    s.background.kind = BackgroundDesc::Kind::Map;
    s.background.image = 7;
    s.background.color = Vec3(0.25f);
    Diagnostics d;
    auto rs = RenderScene::bake(s, {}, d);
    CHECK(has_warning(d, "environment map"));
    CHECK(rs->background() == Vec3(0.25f));
    // Bad values are errors or warnings with the place named.
    std::string bad = dir.write("bad.json", std::string(kSceneHead) +
        R"("background": {"kind": "sky", "turbidity": 50, "intensity": -1}, "sun": {"irradiance": -3}})");
    LoadResult rb = load_native_scene(bad);
    CHECK(has_warning(rb.diagnostics, "turbidity"));
    CHECK(rb.diagnostics.has_errors());
}

TEST_CASE("Native scene: a sky with its sun bakes a sky table and a sun from the sky model", "[lights][native][sky]") {
    Dir dir;
    std::string scene = dir.write("s.json", std::string(kSceneHead) +
        R"("background": {"kind": "sky", "turbidity": 4, "ground_albedo": [0.2, 0.2, 0.2]}, "sun": {"elevation_deg": 10}})");
    LoadResult r = load_native_scene(scene);
    REQUIRE(r.scene);
    Diagnostics d;
    auto rs = RenderScene::bake(*r.scene, {}, d);
    REQUIRE(rs->effects().has(Effect::Sky));
    REQUIRE(rs->lighting().sun);
    Vec3 e = rs->lighting().sun->irradiance();
    INFO(e.x << " " << e.y << " " << e.z);
    CHECK(e.x < 3.0f);
    CHECK(e.x > e.z);  // a low sun is reddened
    CHECK(rs->lighting().sky_bake_seconds < 5.0);
}

TEST_CASE("Punctual lights bake without the old 'not rendered' warning", "[lights]") {
    SceneDesc s;
    LightDesc l;
    l.kind = LightDesc::Kind::Spot;
    s.lights.push_back(l);
    LightDesc bad;
    bad.transform = Mat4d(0.0);  // degenerate: skipped with a warning
    bad.name = "degenerate";
    s.lights.push_back(bad);
    Diagnostics d;
    auto rs = RenderScene::bake(s, {}, d);
    CHECK(rs->effects().has(Effect::PunctualLights));
    CHECK(rs->lighting().punctual.size() == 1);
    CHECK(has_warning(d, "degenerate"));
    CHECK_FALSE(has_warning(d, "not rendered"));
}

TEST_CASE("PTCR 2.0 skybox: the map shows each texel where the old program did", "[lights][scn]") {
    Dir dir;
    const int W = 8, H = 4;
    std::vector<uint8_t> px;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) px.insert(px.end(), {uint8_t(30 * x + 10), uint8_t(60 * y + 20), uint8_t(x * y * 7)});
    std::string png = (dir.path / "sky.png").string();
    REQUIRE(stbi_write_png(png.c_str(), W, H, 3, px.data(), W * 3));
    std::string scn = dir.write("s.scn",
        "*Objects\nsphere P=0,0,0,1 A=0,0,0 mat=0 bvh=1 lig=0 fog=0 {0,0,0,1}\n"
        "*Materials\nalbedo type=0 rgb=0,0.5,0.5,0.5,1,1 mer=0,0,0,1,1 nor=0,0.5,0.5,1,1 scl=1 ir=1 tint=0,0,0,0 alpha=0 check=0\n"
        "*Params\nen_sky=1\nskybox=sky.png\nen_fog=0\n");
    LoadResult r = load_scene(scn);
    REQUIRE(r.scene);
    REQUIRE(r.scene->background.kind == BackgroundDesc::Kind::Map);
    Diagnostics d;
    auto rs = RenderScene::bake(*r.scene, {}, d);
    REQUIRE(rs->lighting().env);
    auto lin = [](uint8_t c) {
        float v = float(c) / 255.0f;
        return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
    };
    // The seed: u = (atan2(z, -x) + pi) / 2pi, v = acos(y) / pi. At each texel centre:
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double u = (x + 0.5) / W, v = (y + 0.5) / H;
            double a = 2 * M_PI * u - M_PI, th = M_PI * v;
            Vec3 dirn(float(-std::sin(th) * std::cos(a)), float(std::cos(th)), float(std::sin(th) * std::sin(a)));
            Vec3 got = rs->lighting().env->eval(dirn);
            const uint8_t* p = &px[size_t((y * W + x) * 3)];
            INFO("texel " << x << "," << y);
            CHECK(got.x == Approx(lin(p[0])).margin(1e-4));
            CHECK(got.y == Approx(lin(p[1])).margin(1e-4));
            CHECK(got.z == Approx(lin(p[2])).margin(1e-4));
        }
}

TEST_CASE("PTCR 2.0 procedural sky: the sun follows sun_pos", "[lights][scn]") {
    Dir dir;
    // sun_pos rotates +Y; roll by 60 degrees (A.x) about the seed's axis tilts it off the zenith.
    std::string scn = dir.write("s.scn",
        "*Objects\nsphere P=0,0,0,1 A=0,0,0 mat=0 bvh=1 lig=0 fog=0 {0,0,0,1}\n"
        "*Materials\nalbedo type=0 rgb=0,0.5,0.5,0.5,1,1 mer=0,0,0,1,1 nor=0,0.5,0.5,1,1 scl=1 ir=1 tint=0,0,0,0 alpha=0 check=0\n"
        "*Params\nen_sky=1\nsun_pos=1.0471976,0,0\nen_fog=0\n");
    LoadResult r = load_scene(scn);
    REQUIRE(r.scene);
    CHECK(r.scene->background.kind == BackgroundDesc::Kind::Sky);
    CHECK(r.scene->sun.enabled);
    CHECK(r.scene->sun.elevation_deg == Approx(30.0f).margin(0.01));
}
