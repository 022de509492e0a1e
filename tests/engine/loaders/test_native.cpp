// Tests for PTCR's native JSON scene format (engine/loaders/native_scene.cpp): exact round
// trips, atomic saving and the CLI on a saved scene (diagnostics with lines and model-file
// references are in test_native_diagnostics.cpp and test_native_models.cpp). Every input is
// written by the test into its own temporary directory.
#include <stb_image_write.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "engine/builtin_scenes.h"
#include "engine/loaders/native_scene.h"
#include "engine/scene_loader.h"
#include "native_test_util.h"

using namespace ptcr;
using namespace ptcr::native_test;
namespace fs = std::filesystem;

namespace {

TextureSlot slot(int tex, float k) {
    TextureSlot s;
    s.texture = tex;
    s.texcoord = 1;
    s.scale = 0.5f + k;
    s.transform.offset = Vec2(0.1f * k, -0.2f);
    s.transform.rotation = 0.3f + k;
    s.transform.scale = Vec2(2.0f, 3.0f * k);
    return s;
}

/// A scene where every field of every description differs from its default.
SceneDesc make_everything_scene(const TempDir& dir) {
    SceneDesc s;
    s.name = "everything \"quoted\" \xc3\xa9";
    // A file image (stored as a relative path) and an embedded one (stored as PNG data).
    const uint8_t px[2 * 2 * 3] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 17, 34, 51};
    std::string png = dir.file("tex/checker.png");
    fs::create_directories(dir.path() / "tex");
    REQUIRE(stbi_write_png(png.c_str(), 2, 2, 3, px, 6));
    ImageLoadResult file_img = load_image_file(png);
    REQUIRE(file_img.image);
    file_img.image->name = png;
    s.add_image(*file_img.image);
    Image mem;
    mem.name = "generated: gradient";
    mem.width = 3;
    mem.height = 1;
    mem.channels = 4;
    mem.u8 = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    s.add_image(mem);

    TextureDesc t0;
    t0.name = "file tex";
    t0.image = 0;
    t0.wrap_s = WrapMode::ClampToEdge;
    t0.wrap_t = WrapMode::MirroredRepeat;
    t0.filter = FilterMode::Nearest;
    t0.checker_a = Vec3(0.3f, 0.2f, 0.1f);
    t0.checker_b = Vec3(0.7f, 0.8f, 0.9f);
    t0.checker_scale = 3.3f;
    s.add_texture(t0);
    TextureDesc t1 = t0;
    t1.name = "checker";
    t1.kind = TextureDesc::Kind::Checker;
    t1.image = 1;
    s.add_texture(t1);

    MaterialDesc m;
    m.name = "every field";
    m.base_color = Vec3(0.1f, 0.2f, 0.3f);
    m.emission = Vec3(1.5f, 2.5f, 1e-7f);
    m.two_sided_emission = true;
    m.cosine_emission = true;
    m.edge_tint = Vec3(0.9f, 0.8f, 0.7f);
    m.alpha = 0.625f;
    m.base_color_texture = slot(0, 0.1f);
    m.metallic = 0.33f;
    m.roughness = 0.77f;
    m.metallic_roughness_texture = slot(1, 0.2f);
    m.normal_texture = slot(0, 0.3f);
    m.occlusion_texture = slot(1, 0.4f);
    m.emissive_texture = slot(0, 0.5f);
    m.alpha_mode = AlphaMode::Mask;
    m.alpha_cutoff = 0.41f;
    m.double_sided = true;
    m.unlit = true;
    m.ior = 1.33f;
    m.specular = 0.66f;
    m.specular_color = Vec3(0.5f, 0.6f, 0.7f);
    m.specular_texture = slot(1, 0.6f);
    m.specular_color_texture = slot(0, 0.7f);
    m.transmission = 0.9f;
    m.transmission_texture = slot(1, 0.8f);
    m.thickness = 0.05f;
    m.thickness_texture = slot(0, 0.9f);
    m.attenuation_distance = 2.75f;
    m.attenuation_color = Vec3(0.2f, 0.4f, 0.6f);
    m.interior_scattering = Vec3(0.5f, 1.25f, 3.0f);
    m.interior_g = -0.35f;
    m.clearcoat = 0.8f;
    m.clearcoat_texture = slot(1, 1.0f);
    m.clearcoat_roughness = 0.12f;
    m.clearcoat_roughness_texture = slot(0, 1.1f);
    m.clearcoat_normal_texture = slot(1, 1.2f);
    m.sheen_color = Vec3(0.3f, 0.1f, 0.2f);
    m.sheen_color_texture = slot(0, 1.3f);
    m.sheen_roughness = 0.45f;
    m.sheen_roughness_texture = slot(1, 1.4f);
    s.add_material(m);
    MaterialDesc plain;  // defaults, including an infinite attenuation distance
    plain.name = "plain";
    s.add_material(plain);

    MeshDesc mesh;
    mesh.name = "triangle";
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1.0f / 3.0f, 0}};
    mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    mesh.tangents = {{1, 0, 0, 1}, {1, 0, 0, -1}, {1, 0, 0, 1}};
    mesh.uvs = {{0, 0}, {1, 0}, {0, 0.1f}};
    mesh.uvs1 = {{0.5f, 0.5f}, {0.25f, 0}, {0, 1}};
    mesh.colors = {{1, 0, 0, 1}, {0, 1, 0, 0.5f}, {0, 0, 1, 0.1f}};
    mesh.indices = {0, 1, 2};
    s.add_mesh(mesh);

    ObjectDesc o;
    o.name = "tri";
    o.mesh = 0;
    o.material = 0;
    o.transform = compose_trs({1.1, -2.2, 3.3}, {10, 20, 30}, {0.1, 2, 3});
    o.visible = false;
    s.add_object(o);
    ObjectDesc sph;
    sph.name = "ball";
    sph.shape = ShapeKind::Sphere;
    sph.material = 1;
    s.add_object(sph);
    ObjectDesc box;
    box.name = "box";
    box.shape = ShapeKind::Box;
    s.add_object(box);

    CameraDesc c;
    c.name = "dof";
    c.position = {0.1, 0.2, 0.3};
    c.target = {1.0 / 3.0, 0.5, -0.7};
    c.up = {0, 0, 1};
    c.orthographic = true;
    c.ortho_height = 3.5;
    c.vfov_deg = 27.123456789;
    c.aspect = 16.0 / 9.0;
    c.aperture_radius = 0.01;
    c.fstop = 2.8;
    c.focus_distance = 4.2;
    s.add_camera(c);

    LightDesc l;
    l.name = "spot";
    l.kind = LightDesc::Kind::Spot;
    l.color = Vec3(1.0f, 0.9f, 0.8f);
    l.intensity = 123.456f;
    l.range = 10.0f;
    l.inner_cone = 0.1f;
    l.outer_cone = 0.6f;
    l.transform = compose_trs({0, 3, 0}, {-90, 0, 0}, {1, 1, 1});
    s.lights.push_back(l);
    LightDesc sun = l;
    sun.name = "sun";
    sun.kind = LightDesc::Kind::Directional;
    s.lights.push_back(sun);
    LightDesc point = l;
    point.name = "point";
    point.kind = LightDesc::Kind::Point;
    s.lights.push_back(point);

    s.background.color = Vec3(0.01f, 0.02f, 0.03f);
    s.fog.enabled = true;
    s.fog.medium.sigma_a = Vec3(0.01f, 0.0f, 0.3f);
    s.fog.medium.sigma_s = Vec3(0.1f, 0.2f, 0.7f);
    s.fog.medium.g = 0.85f;
    s.settings.spp = 256;
    s.settings.sampler = SamplerKind::Independent;  // not the default
    s.settings.max_bounces = 5;
    s.settings.roulette_depth = -1;
    s.settings.width = 320;
    s.settings.height = 200;
    return s;
}

}  // namespace

TEST_CASE("native: built-in scenes round-trip exactly", "[native]") {
    TempDir dir;
    SceneDesc cornell = make_cornell_box();
    check_scene(round_trip(cornell, dir, "cornell.ptcr.json"), cornell);
    SceneDesc chart = make_material_chart();
    check_scene(round_trip(chart, dir, "materials.json"), chart);
    // Readable: floats are written in their shortest form.
    std::string text = read_text(dir.file("cornell.ptcr.json"));
    CHECK(text.find("0.725") != std::string::npos);
    CHECK(text.find("0.7250000") == std::string::npos);
    CHECK(text.find("\"ptcr\": 1") != std::string::npos);
}

TEST_CASE("native: every field round-trips exactly", "[native]") {
    TempDir dir;
    SceneDesc s = make_everything_scene(dir);
    // Saved into a subfolder: the file image is written relative to it.
    fs::create_directories(dir.path() / "scenes");
    SceneDesc back = round_trip(s, dir, "scenes/all.ptcr.json");
    check_scene(back, s);
    std::string text = read_text(dir.file("scenes/all.ptcr.json"));
    CHECK(text.find("\"file\": \"../tex/checker.png\"") != std::string::npos);
    CHECK(text.find("data:image/png;base64,") != std::string::npos);
    CHECK(text.find("\"attenuation_distance\": \"infinity\"") != std::string::npos);
    // And again from the reloaded scene: saving is stable.
    check_scene(round_trip(back, dir, "scenes/again.ptcr.json"), s);
    CHECK(read_text(dir.file("scenes/again.ptcr.json")) == text);
}

TEST_CASE("native: load_scene dispatches .json files", "[native]") {
    TempDir dir;
    REQUIRE_FALSE(save_native_scene(make_cornell_box(), dir.file("box.ptcr.json")));
    LoadResult r = load_scene(dir.file("box.ptcr.json"));
    INFO(dump(r));
    REQUIRE(r.scene);
    CHECK(r.scene->objects.size() == make_cornell_box().objects.size());
    // The stored black background stays: no default lighting for native files.
    CHECK(r.scene->background.color == Vec3(0.0f));
    CHECK(r.diagnostics.all().empty());
}

TEST_CASE("native: the media built-ins (fog, scattering interiors) round-trip exactly", "[native]") {
    TempDir dir;
    SceneDesc fog = make_fog_shafts_scene(), murky = make_murky_glass_scene();
    check_scene(round_trip(fog, dir, "fog.ptcr.json"), fog);
    check_scene(round_trip(murky, dir, "murky.ptcr.json"), murky);
}

TEST_CASE("native: float images without a file are stored as missing", "[native]") {
    TempDir dir;
    SceneDesc s;
    Image f;
    f.name = "hdr in memory";
    f.width = f.height = 1;
    f.channels = 3;
    f.f32 = {1.0f, 2.0f, 3.0f};
    s.add_image(f);
    std::string warnings;
    REQUIRE_FALSE(save_native_scene(s, dir.file("f.json"), &warnings));
    CHECK(warnings.find("hdr in memory") != std::string::npos);
    LoadResult r = load_native_scene(dir.file("f.json"));
    REQUIRE(r.scene);
    CHECK(r.scene->images.size() == 1);
    CHECK(find_diag(r, Severity::Warning, "missing-texture"));
}

TEST_CASE("native: saving is atomic", "[native]") {
    TempDir dir;
    std::string path = dir.file("keep.json");
    REQUIRE_FALSE(save_native_scene(make_cornell_box(), path));
    std::string before = read_text(path);
    // The temporary file cannot be created: the save fails and the old file stays.
    fs::create_directories(path + ".tmp");
    std::optional<std::string> err = save_native_scene(make_material_chart(), path);
    REQUIRE(err);
    CHECK(err->find("keep.json") != std::string::npos);
    CHECK(read_text(path) == before);
    fs::remove_all(path + ".tmp");
    // A missing folder, or a directory in the way: errors, nothing left behind.
    CHECK(save_native_scene(make_cornell_box(), dir.file("no/such/dir/x.json")));
    fs::create_directories(dir.path() / "adir.json");
    CHECK(save_native_scene(make_cornell_box(), dir.file("adir.json")));
    CHECK_FALSE(fs::exists(dir.file("adir.json.tmp")));
    // Success replaces the file and leaves no temporary.
    REQUIRE_FALSE(save_native_scene(make_material_chart(), path));
    CHECK(read_text(path) != before);
    CHECK_FALSE(fs::exists(path + ".tmp"));
}

TEST_CASE("native: non-finite numbers are not saved", "[native]") {
    TempDir dir;
    std::string path = dir.file("nan.json");
    REQUIRE_FALSE(save_native_scene(make_cornell_box(), path));
    std::string before = read_text(path);
    SceneDesc s = make_cornell_box();
    s.materials[0].roughness = std::nanf("");
    std::optional<std::string> err = save_native_scene(s, path);
    REQUIRE(err);
    CHECK(err->find("NaN") != std::string::npos);
    CHECK(read_text(path) == before);
    s = make_cornell_box();
    s.meshes.edit(0).positions[0].x = kInfinity;
    CHECK(save_native_scene(s, path));
}

TEST_CASE("native: ptcr info and render work on a saved Cornell box", "[native]") {
    // The ptcr binary lives next to this test's folder in the build tree (bin/ptcr).
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    fs::path ptcr = exe.parent_path().parent_path() / "bin" / "ptcr";
    if (ec || !fs::exists(ptcr)) {
        WARN("ptcr binary not found next to the tests; skipping the CLI check");
        return;
    }
    TempDir dir;
    std::string scene = dir.file("cornell.ptcr.json");
    REQUIRE_FALSE(save_native_scene(make_cornell_box(), scene));
    std::string out = dir.file("x.png");
    std::string info = "'" + ptcr.string() + "' info '" + scene + "' > '" + dir.file("info.txt") +
                       "' 2>&1";
    CHECK(std::system(info.c_str()) == 0);
    CHECK(read_text(dir.file("info.txt")).find("emissive") != std::string::npos);
    std::string render = "'" + ptcr.string() + "' render '" + scene +
                         "' --spp 1 --width 16 -q -o '" + out + "' > /dev/null 2>&1";
    CHECK(std::system(render.c_str()) == 0);
    CHECK(fs::exists(out));
}
