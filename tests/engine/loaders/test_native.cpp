// Tests for PTCR's native JSON scene format (engine/loaders/native_scene.cpp): exact round
// trips, diagnostics with lines, model-file references, atomic saving and the CLI on a saved
// scene. Every input is written by the test into its own temporary directory.
#include <stb_image_write.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/builtin_scenes.h"
#include "engine/loaders/native_scene.h"
#include "engine/scene_loader.h"

using namespace ptcr;
namespace fs = std::filesystem;

namespace {

/// A fresh directory under the system temp dir, removed when the test ends.
class TempDir {
  public:
    TempDir() {
        static std::atomic<int> counter{0};
        path_ = fs::temp_directory_path() /
                ("ptcr_native_test_" + std::to_string(::getpid()) + "_" +
                 std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    std::string write(const std::string& name, const std::string& text) const {
        fs::path p = path_ / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    fs::path path() const { return path_; }

  private:
    fs::path path_;
};

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string dump(const LoadResult& r) {
    std::string s;
    for (const Diagnostic& d : r.diagnostics.all()) s += format_diagnostic(d) + "\n";
    return s;
}

/// The first diagnostic of `sev` whose message contains `text`, or null.
const Diagnostic* find_diag(const LoadResult& r, Severity sev, const std::string& text) {
    for (const Diagnostic& d : r.diagnostics.all())
        if (d.severity == sev && d.message.find(text) != std::string::npos) return &d;
    return nullptr;
}

// --- Field-by-field comparison (exact: floats must round-trip bit for bit) ------------------

void check_slot(const TextureSlot& a, const TextureSlot& b) {
    CHECK(a.texture == b.texture);
    CHECK(a.texcoord == b.texcoord);
    CHECK(a.scale == b.scale);
    CHECK(a.transform.offset == b.transform.offset);
    CHECK(a.transform.rotation == b.transform.rotation);
    CHECK(a.transform.scale == b.transform.scale);
}

void check_material(const MaterialDesc& a, const MaterialDesc& b) {
    INFO("material " << a.name);
    CHECK(a.name == b.name);
    CHECK(a.base_color == b.base_color);
    CHECK(a.emission == b.emission);
    CHECK(a.two_sided_emission == b.two_sided_emission);
    CHECK(a.cosine_emission == b.cosine_emission);
    CHECK(a.edge_tint == b.edge_tint);
    CHECK(a.alpha == b.alpha);
    check_slot(a.base_color_texture, b.base_color_texture);
    CHECK(a.metallic == b.metallic);
    CHECK(a.roughness == b.roughness);
    check_slot(a.metallic_roughness_texture, b.metallic_roughness_texture);
    check_slot(a.normal_texture, b.normal_texture);
    check_slot(a.occlusion_texture, b.occlusion_texture);
    check_slot(a.emissive_texture, b.emissive_texture);
    CHECK(a.alpha_mode == b.alpha_mode);
    CHECK(a.alpha_cutoff == b.alpha_cutoff);
    CHECK(a.double_sided == b.double_sided);
    CHECK(a.unlit == b.unlit);
    CHECK(a.ior == b.ior);
    CHECK(a.specular == b.specular);
    CHECK(a.specular_color == b.specular_color);
    check_slot(a.specular_texture, b.specular_texture);
    check_slot(a.specular_color_texture, b.specular_color_texture);
    CHECK(a.transmission == b.transmission);
    check_slot(a.transmission_texture, b.transmission_texture);
    CHECK(a.thickness == b.thickness);
    check_slot(a.thickness_texture, b.thickness_texture);
    CHECK(a.attenuation_distance == b.attenuation_distance);
    CHECK(a.attenuation_color == b.attenuation_color);
    CHECK(a.interior_scattering == b.interior_scattering);
    CHECK(a.interior_g == b.interior_g);
    CHECK(a.clearcoat == b.clearcoat);
    check_slot(a.clearcoat_texture, b.clearcoat_texture);
    CHECK(a.clearcoat_roughness == b.clearcoat_roughness);
    check_slot(a.clearcoat_roughness_texture, b.clearcoat_roughness_texture);
    check_slot(a.clearcoat_normal_texture, b.clearcoat_normal_texture);
    CHECK(a.sheen_color == b.sheen_color);
    check_slot(a.sheen_color_texture, b.sheen_color_texture);
    CHECK(a.sheen_roughness == b.sheen_roughness);
    check_slot(a.sheen_roughness_texture, b.sheen_roughness_texture);
}

void check_scene(const SceneDesc& a, const SceneDesc& b, bool compare_image_names = true) {
    CHECK(a.name == b.name);
    REQUIRE(a.meshes.size() == b.meshes.size());
    for (size_t i = 0; i < a.meshes.size(); ++i) {
        const MeshDesc &x = a.meshes[i], &y = b.meshes[i];
        CHECK(x.name == y.name);
        CHECK(x.positions == y.positions);
        CHECK(x.normals == y.normals);
        CHECK(x.tangents == y.tangents);
        CHECK(x.uvs == y.uvs);
        CHECK(x.uvs1 == y.uvs1);
        CHECK(x.colors == y.colors);
        CHECK(x.indices == y.indices);
        CHECK(x.source.file == y.source.file);
        CHECK(x.source.scene == y.source.scene);
        CHECK(x.source.index == y.source.index);
    }
    REQUIRE(a.materials.size() == b.materials.size());
    for (size_t i = 0; i < a.materials.size(); ++i) check_material(a.materials[i], b.materials[i]);
    REQUIRE(a.objects.size() == b.objects.size());
    for (size_t i = 0; i < a.objects.size(); ++i) {
        const ObjectDesc &x = a.objects[i], &y = b.objects[i];
        CHECK(x.name == y.name);
        CHECK(x.shape == y.shape);
        CHECK(x.mesh == y.mesh);
        CHECK(x.material == y.material);
        CHECK(x.transform == y.transform);
        CHECK(x.visible == y.visible);
    }
    REQUIRE(a.cameras.size() == b.cameras.size());
    for (size_t i = 0; i < a.cameras.size(); ++i) {
        const CameraDesc &x = a.cameras[i], &y = b.cameras[i];
        CHECK(x.name == y.name);
        CHECK(x.position == y.position);
        CHECK(x.target == y.target);
        CHECK(x.up == y.up);
        CHECK(x.orthographic == y.orthographic);
        CHECK(x.ortho_height == y.ortho_height);
        CHECK(x.vfov_deg == y.vfov_deg);
        CHECK(x.aspect == y.aspect);
        CHECK(x.aperture_radius == y.aperture_radius);
        CHECK(x.fstop == y.fstop);
        CHECK(x.focus_distance == y.focus_distance);
    }
    REQUIRE(a.images.size() == b.images.size());
    for (size_t i = 0; i < a.images.size(); ++i) {
        const Image &x = a.images[i], &y = b.images[i];
        if (compare_image_names) CHECK(x.name == y.name);
        CHECK(x.width == y.width);
        CHECK(x.height == y.height);
        CHECK(x.channels == y.channels);
        CHECK(x.u8 == y.u8);
        CHECK(x.f32 == y.f32);
    }
    REQUIRE(a.textures.size() == b.textures.size());
    for (size_t i = 0; i < a.textures.size(); ++i) {
        const TextureDesc &x = a.textures[i], &y = b.textures[i];
        CHECK(x.name == y.name);
        CHECK(x.kind == y.kind);
        CHECK(x.image == y.image);
        CHECK(x.wrap_s == y.wrap_s);
        CHECK(x.wrap_t == y.wrap_t);
        CHECK(x.filter == y.filter);
        CHECK(x.checker_a == y.checker_a);
        CHECK(x.checker_b == y.checker_b);
        CHECK(x.checker_scale == y.checker_scale);
    }
    REQUIRE(a.lights.size() == b.lights.size());
    for (size_t i = 0; i < a.lights.size(); ++i) {
        const LightDesc &x = a.lights[i], &y = b.lights[i];
        CHECK(x.name == y.name);
        CHECK(x.kind == y.kind);
        CHECK(x.color == y.color);
        CHECK(x.intensity == y.intensity);
        CHECK(x.range == y.range);
        CHECK(x.inner_cone == y.inner_cone);
        CHECK(x.outer_cone == y.outer_cone);
        CHECK(x.transform == y.transform);
    }
    CHECK(a.background.color == b.background.color);
    CHECK(a.fog.enabled == b.fog.enabled);
    CHECK(a.fog.medium.sigma_a == b.fog.medium.sigma_a);
    CHECK(a.fog.medium.sigma_s == b.fog.medium.sigma_s);
    CHECK(a.fog.medium.g == b.fog.medium.g);
    CHECK(a.settings.spp == b.settings.spp);
    CHECK(a.settings.max_bounces == b.settings.max_bounces);
    CHECK(a.settings.sampler == b.settings.sampler);
    CHECK(a.settings.width == b.settings.width);
    CHECK(a.settings.height == b.settings.height);
}

SceneDesc round_trip(const SceneDesc& s, const TempDir& dir, const std::string& name) {
    std::string path = dir.file(name);
    std::optional<std::string> err = save_native_scene(s, path);
    REQUIRE_FALSE(err);
    LoadResult r = load_native_scene(path);
    INFO(dump(r));
    REQUIRE(r.scene);
    CHECK_FALSE(find_diag(r, Severity::Warning, ""));
    return *r.scene;
}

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
    s.settings.sampler = SamplerKind::Sobol;
    s.settings.max_bounces = 5;
    s.settings.width = 320;
    s.settings.height = 200;
    return s;
}

/// Loads `text` written as `name` into `dir`.
LoadResult load_text(const TempDir& dir, const std::string& text,
                     const std::string& name = "scene.ptcr.json") {
    return load_native_scene(dir.write(name, text));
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

TEST_CASE("native: invalid JSON reports its line", "[native]") {
    TempDir dir;
    LoadResult r = load_text(dir, "{\n  \"ptcr\": 1,\n  \"name\": \"x\"\n  \"objects\": []\n}\n");
    REQUIRE_FALSE(r.scene);
    const Diagnostic* d = find_diag(r, Severity::Error, "invalid JSON");
    REQUIRE(d);
    CHECK(d->loc.line == 4);
    CHECK(d->loc.file.find("scene.ptcr.json") != std::string::npos);
    // NaN is not JSON: also a parse error, on its line.
    r = load_text(dir, "{\"ptcr\": 1,\n\"background\": {\"color\": [NaN, 0, 0]}}");
    REQUIRE_FALSE(r.scene);
    d = find_diag(r, Severity::Error, "invalid JSON");
    REQUIRE(d);
    CHECK(d->loc.line == 2);
    // Truncated.
    r = load_text(dir, "{\"ptcr\": 1,\n\"objects\": [\n");
    REQUIRE_FALSE(r.scene);
    REQUIRE(find_diag(r, Severity::Error, "invalid JSON"));
}

TEST_CASE("native: wrong types and bad values are errors on their line", "[native]") {
    TempDir dir;
    LoadResult r = load_text(dir, R"({
  "ptcr": 1,
  "materials": [
    {"name": "a",
     "roughness": "high"}
  ]
})");
    REQUIRE_FALSE(r.scene);
    const Diagnostic* d = find_diag(r, Severity::Error, "materials[0].roughness");
    INFO(dump(r));
    REQUIRE(d);
    CHECK(d->loc.line == 5);
    CHECK(d->message.find("expected a number") != std::string::npos);

    r = load_text(dir, "{\"ptcr\": 1,\n\"background\": {\n\"color\": [1e999, 0, 0]}}");
    REQUIRE_FALSE(r.scene);
    d = find_diag(r, Severity::Error, "not a finite number");
    INFO(dump(r));
    REQUIRE(d);
    CHECK(d->loc.line == 3);

    r = load_text(dir, "{\"ptcr\": 1,\n\"settings\": {\"spp\": 1e30}}");
    REQUIRE_FALSE(r.scene);
    d = find_diag(r, Severity::Error, "settings.spp");
    REQUIRE(d);
    CHECK(d->loc.line == 2);

    r = load_text(dir, "{\"ptcr\": 1, \"materials\": [{\"base_color\": [1e39, 0, 0]}]}");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "out of range"));

    r = load_text(dir, "{\"ptcr\": 1, \"objects\": {}}");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "expected an array"));

    r = load_text(dir, "{\"ptcr\": 1, \"objects\": [{\"shape\": \"cone\"}]}");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "expected one of mesh, sphere, quad, box"));

    r = load_text(dir, "[1, 2]");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "expected a JSON object"));

    r = load_text(dir, "{\"name\": \"no version\"}");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "not a PTCR scene file"));

    r = load_text(dir, "{\"ptcr\": 2}");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "unsupported format version"));
}

TEST_CASE("native: the media built-ins (fog, scattering interiors) round-trip exactly", "[native]") {
    TempDir dir;
    SceneDesc fog = make_fog_shafts_scene(), murky = make_murky_glass_scene();
    check_scene(round_trip(fog, dir, "fog.ptcr.json"), fog);
    check_scene(round_trip(murky, dir, "murky.ptcr.json"), murky);
}

TEST_CASE("native: bad fog and interior media are errors on their line", "[native]") {
    TempDir dir;
    LoadResult r = load_text(dir, R"({
  "ptcr": 1,
  "fog": {"enabled": true,
          "sigma_a": [0.1, -0.2, 0],
          "g": 1.0},
  "materials": [
    {"name": "water",
     "interior_scattering": [1, 2, -3],
     "interior_g": -1.5}
  ]
})");
    INFO(dump(r));
    REQUIRE_FALSE(r.scene);
    const Diagnostic* d = find_diag(r, Severity::Error, "fog.sigma_a");
    REQUIRE(d);
    CHECK(d->loc.line == 4);
    CHECK(d->message.find(">= 0") != std::string::npos);
    d = find_diag(r, Severity::Error, "fog.g");
    REQUIRE(d);
    CHECK(d->loc.line == 5);
    d = find_diag(r, Severity::Error, "materials[0].interior_scattering");
    REQUIRE(d);
    CHECK(d->loc.line == 8);
    d = find_diag(r, Severity::Error, "materials[0].interior_g");
    REQUIRE(d);
    CHECK(d->loc.line == 9);
    CHECK(d->message.find("(-1, 1)") != std::string::npos);
    // A typo in the fog block warns; valid values load.
    r = load_text(dir, R"({"ptcr": 1, "fog": {"enabled": true, "sigma_s": [0.5, 0.5, 0.5], "density": 2}})");
    REQUIRE(r.scene);
    CHECK(r.scene->fog.enabled);
    CHECK(r.scene->fog.medium.sigma_s == Vec3(0.5f));
    CHECK(find_diag(r, Severity::Warning, "unknown key 'density'"));
}

TEST_CASE("native: unknown keys warn with their line", "[native]") {
    TempDir dir;
    LoadResult r = load_text(dir, R"({
  "ptcr": 1,
  "materials": [
    {
      "name": "a",
      "roughnes": 0.5
    }
  ],
  "objects": [
    {"shape": "sphere", "material": 0,
     "colour": 1}
  ],
  "extra": true
})");
    INFO(dump(r));
    REQUIRE(r.scene);
    const Diagnostic* d = find_diag(r, Severity::Warning, "'roughnes'");
    REQUIRE(d);
    CHECK(d->loc.line == 6);
    d = find_diag(r, Severity::Warning, "'colour'");
    REQUIRE(d);
    CHECK(d->loc.line == 11);
    d = find_diag(r, Severity::Warning, "'extra'");
    REQUIRE(d);
    CHECK(d->loc.line == 13);
}

TEST_CASE("native: out-of-range indices are errors", "[native]") {
    TempDir dir;
    LoadResult r = load_text(dir, R"({
  "ptcr": 1,
  "materials": [{"name": "only"}],
  "objects": [
    {"shape": "sphere",
     "material": 3}
  ]
})");
    REQUIRE_FALSE(r.scene);
    const Diagnostic* d = find_diag(r, Severity::Error, "objects[0].material");
    INFO(dump(r));
    REQUIRE(d);
    CHECK(d->loc.line == 6);
    CHECK(d->message.find("there is 1 material") != std::string::npos);

    r = load_text(dir, R"({"ptcr": 1, "meshes": [{"positions": [0,0,0, 1,0,0, 0,1,0],
      "indices": [0, 1, 3]}]})");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "not a vertex index below 3"));

    r = load_text(dir, R"({"ptcr": 1, "meshes": [{"positions": [0,0,0, 1,0,0, 0,1,0],
      "normals": [0,0,1]}]})");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "1 values for 3 vertices"));

    r = load_text(dir, R"({"ptcr": 1, "textures": [{"image": 0}]})");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "textures[0].image"));
}

TEST_CASE("native: empty files, directories and missing files", "[native]") {
    TempDir dir;
    LoadResult r = load_text(dir, "");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "empty file"));
    r = load_text(dir, "  \n\n");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "empty file"));

    fs::create_directories(dir.path() / "d.json");
    r = load_native_scene(dir.file("d.json"));
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "is a directory"));
    r = load_scene(dir.file("d.json"));
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "is a directory"));

    r = load_native_scene(dir.file("nope.json"));
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "cannot open"));
}

TEST_CASE("native: model files are imported and merged", "[native]") {
    TempDir dir;
    dir.write("models/tri.obj", "mtllib tri.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
    dir.write("models/tri.mtl", "newmtl red\nKd 1 0 0\n");
    LoadResult r = load_text(dir, R"({
  "ptcr": 1,
  "materials": [{"name": "inline"}],
  "meshes": [
    {"name": "inline quad", "positions": [0,0,0, 1,0,0, 1,1,0], "indices": [0, 1, 2]},
    {"file": "models/tri.obj"}
  ],
  "objects": [
    {"name": "mine", "mesh": 0, "material": 0,
     "transform": {"translation": [1, 2, 3], "rotation_deg": [0, 90, 0], "scale": [2, 2, 2]}}
  ]
})");
    INFO(dump(r));
    REQUIRE(r.scene);
    const SceneDesc& s = *r.scene;
    REQUIRE(s.meshes.size() == 2);
    REQUIRE(s.objects.size() == 2);
    CHECK(s.objects[0].name == "mine");
    CHECK(s.objects[0].transform == compose_trs({1, 2, 3}, {0, 90, 0}, {2, 2, 2}));
    // The imported object points at the imported mesh and material, after the inline ones.
    CHECK(s.objects[1].mesh == 1);
    REQUIRE(s.objects[1].material >= 1);
    CHECK(s.materials[static_cast<size_t>(s.objects[1].material)].base_color == Vec3(1, 0, 0));

    // Referencing the model entry as a mesh is an error.
    r = load_text(dir, R"({"ptcr": 1, "meshes": [{"file": "models/tri.obj"}],
      "objects": [{"mesh": 0}]})");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "is a model file"));

    r = load_text(dir, "{\"ptcr\": 1,\n\"meshes\": [\n{\"file\": \"models/missing.gltf\"}]}");
    REQUIRE_FALSE(r.scene);
    const Diagnostic* d = find_diag(r, Severity::Error, "not found");
    REQUIRE(d);
    CHECK(d->loc.line == 3);

    r = load_text(dir, "{\"ptcr\": 1, \"meshes\": [{\"file\": \"other.json\"}]}");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "is not .gltf, .glb or .obj"));
}

TEST_CASE("native: an imported glTF saves as mesh references and round-trips", "[native]") {
    TempDir dir;
    std::string model = std::string(PTCR_TEST_DATA) + "/gltf/quad_camera_light.gltf";
    LoadResult r = load_text(dir, "{\"ptcr\": 1, \"meshes\": [{\"file\": \"" + model +
                                      "\", \"scene\": 0}]}");
    INFO(dump(r));
    REQUIRE(r.scene);
    CHECK_FALSE(r.scene->objects.empty());
    CHECK_FALSE(r.scene->cameras.empty());
    CHECK_FALSE(r.scene->lights.empty());
    for (const MeshDesc& m : r.scene->meshes) {
        CHECK(m.source.file.find("quad_camera_light.gltf") != std::string::npos);
        CHECK(m.source.scene == 0);
    }
    check_scene(round_trip(*r.scene, dir, "expanded.ptcr.json"), *r.scene, false);
    // The meshes were written as references to the model, not as vertex data.
    std::string text = read_text(dir.file("expanded.ptcr.json"));
    CHECK(text.find("\"mesh\": 0") != std::string::npos);
    CHECK(text.find("\"positions\"") == std::string::npos);
    // Saved again after loading: still references, byte for byte the same file.
    LoadResult again = load_native_scene(dir.file("expanded.ptcr.json"));
    REQUIRE(again.scene);
    CHECK(again.scene->meshes[0].source.file == r.scene->meshes[0].source.file);
    REQUIRE_FALSE(save_native_scene(*again.scene, dir.file("again.ptcr.json")));
    CHECK(read_text(dir.file("again.ptcr.json")) == text);
}

TEST_CASE("native: mesh references to a model that changed are errors on their line", "[native]") {
    TempDir dir;
    dir.write("m/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    LoadResult r = load_text(dir, "{\"ptcr\": 1,\n\"meshes\": [\n{\"file\": \"m/tri.obj\", \"mesh\": 3}]}");
    CHECK_FALSE(r.scene);
    const Diagnostic* d = find_diag(r, Severity::Error, "has 1 meshes, not 4");
    REQUIRE(d);
    CHECK(d->loc.line == 3);
    r = load_text(dir, "{\"ptcr\": 1, \"meshes\": [{\"file\": \"m/gone.obj\", \"mesh\": 0}]}");
    CHECK_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "not found"));
    // A model saved without its file (authored inline) keeps its vertex data.
    SceneDesc s;
    MeshDesc m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1, 2};
    m.source = {dir.file("m/deleted.obj"), -1, 0};
    s.add_mesh(m);
    REQUIRE_FALSE(save_native_scene(s, dir.file("inline.json")));
    CHECK(read_text(dir.file("inline.json")).find("\"positions\"") != std::string::npos);
}

TEST_CASE("native: unreadable images warn and use the missing texture", "[native]") {
    TempDir dir;
    LoadResult r = load_text(dir, R"({
  "ptcr": 1,
  "images": [
    {"file": "nope.png"},
    {"name": "bad", "data": "data:image/png;base64,AAAA"}
  ]
})");
    INFO(dump(r));
    REQUIRE(r.scene);
    REQUIRE(r.scene->images.size() == 2);
    const Diagnostic* d = find_diag(r, Severity::Warning, "images[0]");
    REQUIRE(d);
    CHECK(d->loc.line == 4);
    CHECK(find_diag(r, Severity::Warning, "images[1]"));
    CHECK(r.scene->images[0].width > 0);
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

TEST_CASE("native: deep nesting and hostile input do not crash", "[native]") {
    TempDir dir;
    std::string deep = "{\"ptcr\": 1, \"objects\": [" + std::string(100000, '[') +
                       std::string(100000, ']') + "]}";
    LoadResult r = load_text(dir, deep);
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "nesting deeper than"));
    r = load_text(dir, "{\"ptcr\": 1, \"objects\": [{\"mesh\": 1e300}, {\"material\": -2},"
                       " {\"material\": 0.5}, {\"visible\": 1}, {\"name\": 3}]}");
    REQUIRE_FALSE(r.scene);
    CHECK(find_diag(r, Severity::Error, "objects[0].mesh"));
    CHECK(find_diag(r, Severity::Error, "objects[1].material"));
    CHECK(find_diag(r, Severity::Error, "objects[2].material"));
    CHECK(find_diag(r, Severity::Error, "objects[3].visible"));
    CHECK(find_diag(r, Severity::Error, "objects[4].name"));
    r = load_text(dir, std::string("{\"ptcr\": 1, \"name\": \"\xff\xfe\"}"));
    REQUIRE_FALSE(r.scene);  // invalid UTF-8 is invalid JSON
    CHECK(find_diag(r, Severity::Error, "invalid JSON"));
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
