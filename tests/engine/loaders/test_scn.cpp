// Tests for the PTCR 2.0 `.scn` importer (engine/loaders/scn_loader.h). The scenes in
// tests/data/scn/ are hand-written from PTCR 2.0's grammar (docs/history.md#the-scn-format);
// binary `.msh` edge cases are written by the tests into their own temporary directory.
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "temp_dir.h"
#include "engine/loaders/scn_loader.h"
#include "engine/scene_loader.h"

using namespace ptcr;
namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(PTCR_TEST_DATA) + "/scn/";

using test::TempDir;  // tests/temp_dir.h

void put_u32(std::string& s, uint32_t v) {
    for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void put_f32(std::string& s, float f) {
    uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof f);
    put_u32(s, bits);
}

/// A .msh image: header, vertices, faces (the counts may lie, for the error cases).
std::string msh_bytes(uint32_t nv, uint32_t nf, const std::vector<Vec3>& v,
                      const std::vector<uint32_t>& idx) {
    std::string s;
    put_u32(s, nv);
    put_u32(s, nf);
    for (const Vec3& p : v) put_f32(s, p.x), put_f32(s, p.y), put_f32(s, p.z);
    for (uint32_t i : idx) put_u32(s, i);
    return s;
}

const Diagnostic* find_diag(const LoadResult& r, Severity sev, const std::string& text) {
    for (const Diagnostic& d : r.diagnostics.all())
        if (d.severity == sev && d.message.find(text) != std::string::npos) return &d;
    return nullptr;
}

int errors_on_line(const LoadResult& r, int line) {
    int n = 0;
    for (const Diagnostic& d : r.diagnostics.all())
        n += d.severity == Severity::Error && d.loc.line == line;
    return n;
}

bool near(const Vec3d& a, const Vec3d& b, double eps = 1e-5) { return glm::length(a - b) < eps; }
bool near(const Vec3& a, const Vec3& b, float eps = 1e-4f) { return glm::length(a - b) < eps; }

Vec3d centre(const ObjectDesc& o) { return transform_point(o.transform, Vec3d(0.0)); }
double radius(const ObjectDesc& o) { return glm::length(transform_vector(o.transform, {1, 0, 0})); }

}  // namespace

TEST_CASE("scn: the Cornell box preset loads with its objects, materials and camera") {
    LoadResult r = load_scn(kData + "cornell.scn");
    REQUIRE(r.scene);
    CHECK_FALSE(r.diagnostics.has_errors());
    const SceneDesc& s = *r.scene;
    CHECK(s.objects.size() == 9);  // 6 quads (5 walls + light), 3 spheres
    CHECK(s.meshes.size() == 6);
    CHECK(s.materials.size() == 7);
    REQUIRE(s.cameras.size() == 1);
    // Glass: rgb.w = 0 -> transmission 1, a volume, the IOR of the file.
    const MaterialDesc& glass = s.materials[4];
    CHECK(glass.transmission == Approx(1.0f));
    CHECK(glass.thickness > 0.0f);
    CHECK(glass.ior == Approx(1.5f));
    CHECK(glass.roughness == Approx(0.1f));
    CHECK(glass.attenuation_distance == Approx(1.0f));  // tint by absorption, not per interface
    CHECK(glass.attenuation_color.x == Approx(0.73f * 0.73f));
    // GGX metal, "Light" emitter (em squared: 10 -> 100), diffuse walls (colour squared).
    CHECK(s.materials[5].metallic == Approx(1.0f));
    CHECK(s.materials[6].emission.x == Approx(100.0f));
    CHECK(s.materials[6].two_sided_emission);
    CHECK_FALSE(s.materials[6].cosine_emission);
    CHECK(max_component(s.materials[6].base_color) == 0.0f);
    CHECK(s.materials[1].base_color.x == Approx(0.64f));
    CHECK(s.materials[1].specular == 0.0f);  // the Lambert fast path
    CHECK(s.objects[5].material == 6);
    CHECK(s.objects[7].shape == ShapeKind::Sphere);
    CHECK(near(centre(s.objects[7]), {0.28, 0.1, -0.2}));
    CHECK(radius(s.objects[7]) == Approx(0.1));
    // Sky off -> black; fog of mean free path 2 and albedo 1; camera looks down -Z with the
    // f-number converted.
    CHECK(max_component(s.background.color) == 0.0f);
    CHECK(s.fog.enabled);
    CHECK(s.fog.medium.sigma_s == Vec3(0.5f));
    CHECK(s.fog.medium.sigma_a == Vec3(0.0f));
    const CameraDesc& c = s.cameras[0];
    CHECK(near(c.position, {0.2775, 0.2775, 1.0}));
    CHECK(near(c.target, {0.2775, 0.2775, -0.2}));
    CHECK(c.vfov_deg == Approx(40.0));
    CHECK(c.focus_distance == Approx(1.2));
    CHECK(c.fstop == Approx(16.0 * 0.024 / 0.0864));
    CHECK(s.settings.max_bounces == 10);
    CHECK(s.settings.spp == 2);
}

TEST_CASE("scn: primitives follow PTCR 2.0's scale semantics") {
    LoadResult r = load_scn(kData + "primitives.scn");
    REQUIRE(r.scene);
    CHECK_FALSE(r.diagnostics.has_errors());
    const SceneDesc& s = *r.scene;
    REQUIRE(s.objects.size() == 7);
    CHECK(s.meshes.size() == 3);
    // Spheres: centre Q + P (not scaled), radius r * P.w.
    CHECK(near(centre(s.objects[0]), {1, 1, 0}));
    CHECK(radius(s.objects[0]) == Approx(1.0));
    CHECK(near(centre(s.objects[1]), {3, 1, 0}));
    CHECK(radius(s.objects[1]) == Approx(0.5));
    // "missing numbers carry over from the previous line" (with a warning naming line 7).
    CHECK(near(centre(s.objects[2]), {4, 1, 0}));
    const Diagnostic* carry = find_diag(r, Severity::Warning, "carry over");
    REQUIRE(carry);
    CHECK(carry->loc.line == 7);
    // Voxel: axis-aligned, half-side a * P.w, A ignored.
    const ObjectDesc& vox = s.objects[3];
    CHECK(vox.shape == ShapeKind::Box);
    CHECK(near(centre(vox), {0, 2, -4}));
    CHECK(near(transform_vector(vox.transform, {1, 0, 0}), {1.5, 0, 0}));
    // Quad: corners scaled by P.w then moved by P; its A is not re-applied.
    const ObjectDesc& quad = s.objects[4];
    REQUIRE(quad.shape == ShapeKind::Mesh);
    const MeshDesc& qm = s.meshes[static_cast<size_t>(quad.mesh)];
    CHECK(qm.indices.size() == 6);
    CHECK(near(transform_point(quad.transform, Vec3d(qm.positions[0])), {-2, -1, 2}));
    CHECK(near(transform_point(quad.transform, Vec3d(qm.positions[2])), {2, -1, -2}));  // B + C - A
    CHECK(s.meshes[static_cast<size_t>(s.objects[6].mesh)].indices.size() ==
          6);  // a two-poly block
    // Materials: GGX metal with edge tint, checker, alpha pass-through, "Dir. light".
    const MaterialDesc& metal = s.materials[0];
    CHECK(metal.metallic == Approx(1.0f));
    CHECK(metal.roughness == Approx(0.3f));
    CHECK(metal.specular == Approx(1.0f));
    CHECK(near(metal.edge_tint, {0.625f, 0.52f, 0.505f}));
    const MaterialDesc& check = s.materials[1];
    REQUIRE(check.base_color_texture.present());
    const TextureDesc& t = s.textures[static_cast<size_t>(check.base_color_texture.texture)];
    CHECK(t.kind == TextureDesc::Kind::Checker);
    CHECK(near(t.checker_a, {0.81f, 0.01f, 0.01f}));
    CHECK(near(t.checker_b, {0.01f, 0.01f, 0.81f}));
    CHECK(t.checker_scale == Approx(2.0f).epsilon(1e-4));
    CHECK(s.materials[2].alpha_mode == AlphaMode::Blend);
    CHECK(s.materials[2].alpha == Approx(0.5f));
    CHECK(s.materials[2].transmission == 0.0f);
    const MaterialDesc& dir = s.materials[3];
    CHECK(dir.cosine_emission);
    CHECK(near(dir.emission, Vec3(0.63f * 0.63f, 0.28f * 0.28f, 0.0f) * 25.0f));
    // Camera: yaw pi/2 looks down -X; sky on -> constant approximation with a warning.
    const CameraDesc& c = s.cameras[0];
    CHECK(near(c.target, {-4, 1, 5}));
    CHECK(near(c.up, {0, 1, 0}));
    CHECK(c.vfov_deg == Approx(60.0));
    // The procedural sky maps onto the daylight sky and its sun (sun_pos 0: the zenith).
    CHECK(s.background.kind == BackgroundDesc::Kind::Sky);
    CHECK(s.sun.enabled);
    CHECK(s.sun.elevation_deg == Approx(90.0f));
    CHECK(find_diag(r, Severity::Warning, "cam_exp"));
    CHECK_FALSE(find_diag(r, Severity::Warning, "fog"));
    CHECK(s.settings.max_bounces == 5);
    CHECK(s.settings.spp == 8);
}

TEST_CASE("scn: meshes from .obj and .msh, textures by name") {
    LoadResult r = load_scn(kData + "meshes.scn");
    REQUIRE(r.scene);
    CHECK_FALSE(r.diagnostics.has_errors());
    const SceneDesc& s = *r.scene;
    REQUIRE(s.objects.size() == 3);
    CHECK(s.meshes.size() == 2);  // the two tet objects share one mesh
    CHECK(s.objects[1].mesh == s.objects[2].mesh);
    const MeshDesc& tri = s.meshes[static_cast<size_t>(s.objects[0].mesh)];
    CHECK(tri.positions.size() == 4);
    CHECK(tri.indices.size() == 6);
    CHECK(tri.normals.size() == 4);
    // T(P) * S(P.w) * R(A): (1,0,0) yawed 90 degrees -> (0,0,-1), doubled, moved by (1,0,0).
    CHECK(near(transform_point(s.objects[0].transform, {1, 0, 0}), {1, 0, -2}));
    const MeshDesc& tet = s.meshes[static_cast<size_t>(s.objects[1].mesh)];
    CHECK(tet.indices.size() == 12);
    CHECK(near(transform_point(s.objects[2].transform, {0, 0, 1}), {0, 0, -3.5}));
    // grid -> textures/grid.png; a missing name -> warning and the missing-texture checker.
    const MaterialDesc& m0 = s.materials[0];
    REQUIRE(m0.base_color_texture.present());
    const TextureDesc& t0 = s.textures[static_cast<size_t>(m0.base_color_texture.texture)];
    CHECK(s.images[static_cast<size_t>(t0.image)].width == 4);
    CHECK(m0.base_color_texture.transform.scale.x == Approx(2.0f));
    CHECK(find_diag(r, Severity::Warning, "no_such_texture"));
    CHECK(s.materials[1].base_color_texture.present());
    CHECK(near(s.background.color, Vec3(1.0f)));  // sky off: the ambient colour, squared
}

TEST_CASE("scn: malformed lines are reported with their line numbers") {
    LoadResult r = load_scn(kData + "malformed.scn");
    REQUIRE(r.scene);  // the loader keeps going
    CHECK(r.diagnostics.has_errors());
    CHECK(errors_on_line(r, 3) == 0);
    CHECK(errors_on_line(r, 4) == 1);   // unknown object type
    CHECK(errors_on_line(r, 5) == 1);   // bad number in P
    CHECK(errors_on_line(r, 6) == 1);   // too few numbers in the body
    CHECK(errors_on_line(r, 10) == 1);  // material type 9
    CHECK(errors_on_line(r, 11) == 1);  // no type: no material
    CHECK(errors_on_line(r, 12) == 1);  // not an albedo line
    CHECK(errors_on_line(r, 14) == 1);  // bounces=many
    const Diagnostic* unknown = find_diag(r, Severity::Warning, "frobnicate");
    REQUIRE(unknown);
    CHECK(unknown->loc.line == 15);
    CHECK(unknown->loc.file.find("malformed.scn") != std::string::npos);
    const Diagnostic* badmat = find_diag(r, Severity::Warning, "material index 7");
    REQUIRE(badmat);
    CHECK(badmat->loc.line == 7);
    CHECK(r.scene->objects.size() == 2);
    CHECK(r.scene->materials.size() == 2);
    CHECK(r.scene->cameras[0].vfov_deg == Approx(45.0));
    CHECK(format_diagnostic(*find_diag(r, Severity::Error, "cylinder")).find("malformed.scn:4:") !=
          std::string::npos);
}

TEST_CASE("scn: missing, empty and section-less files give clear errors") {
    TempDir dir;
    LoadResult missing = load_scn(kData + "no_such_file.scn");
    CHECK_FALSE(missing.scene);
    CHECK(find_diag(missing, Severity::Error, "no such file"));
    LoadResult empty = load_scn(dir.write("empty.scn", ""));
    CHECK_FALSE(empty.scene);
    CHECK(find_diag(empty, Severity::Error, "empty file"));
    LoadResult none =
        load_scn(dir.write("none.scn", "just some text\nsphere P=0,0,0,1 {0,0,0,1}\n"));
    CHECK_FALSE(none.scene);
    CHECK(find_diag(none, Severity::Error, "no '*' section"));
    LoadResult open = load_scn(dir.write("open.scn", "*O\nsphere P=0,0,0,1 {\n0,0,0,1\n"));
    REQUIRE(open.scene);
    const Diagnostic* d = find_diag(open, Severity::Error, "not closed");
    REQUIRE(d);
    CHECK(d->loc.line == 2);
    LoadResult nomesh =
        load_scn(dir.write("nomesh.scn", "*O\nmesh P=0,0,0,1 A=0,0,0 mat=0 {ghost}\n"));
    REQUIRE(nomesh.scene);
    CHECK(find_diag(nomesh, Severity::Error, "mesh 'ghost' not found"));
    // A broken block header skips its block instead of reading primitives as objects.
    LoadResult block = load_scn(dir.write(
        "block.scn", "*O\ncone P=0,0,0,1 {\n0,0,0,1\n1,1,1,1\n}\nsphere P=0,0,0,1 {0,0,0,1}\n"));
    REQUIRE(block.scene);
    CHECK(block.scene->objects.size() == 1);
    CHECK(errors_on_line(block, 2) == 1);
    CHECK(block.diagnostics.all().size() >= 1);
    for (const Diagnostic& g : block.diagnostics.all())
        CHECK((g.severity != Severity::Error || g.loc.line == 2));
    // Dispatch through load_scene.
    LoadResult via = load_scene(kData + "cornell.scn");
    REQUIRE(via.scene);
    CHECK(via.scene->objects.size() == 9);
}

TEST_CASE("scn: the .msh reader round-trips and rejects broken files") {
    TempDir dir;
    const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5f, 0.5f, 2.0f}};
    const std::vector<uint32_t> f = {0, 1, 2, 0, 1, 3};
    Diagnostics d;
    std::optional<MeshDesc> m = load_msh(dir.write("ok.msh", msh_bytes(4, 2, v, f)), d);
    REQUIRE(m);
    CHECK_FALSE(d.has_errors());
    CHECK(m->positions == v);
    CHECK(m->indices == f);
    CHECK(m->normals.size() == 4);

    auto fails = [&](const std::string& name, const std::string& bytes, const std::string& text) {
        Diagnostics e;
        std::optional<MeshDesc> x = load_msh(dir.write(name, bytes), e);
        CHECK_FALSE(x);
        bool found = false;
        for (const Diagnostic& g : e.all())
            found = found || g.message.find(text) != std::string::npos;
        INFO(name);
        CHECK(found);
    };
    std::string full = msh_bytes(4, 2, v, f);
    fails("short_header.msh", full.substr(0, 6), "truncated .msh header");
    fails("truncated.msh", full.substr(0, full.size() - 5), "truncated .msh");
    fails("absurd.msh", msh_bytes(0xffffffffu, 0xffffffffu, {}, {}), "absurd");
    fails("big.msh", msh_bytes(kMaxMshCount, 1, {}, {}), "truncated");  // under the cap: size check
    fails("index.msh", msh_bytes(4, 2, v, {0, 1, 2, 0, 1, 4}), "vertex index 4");
    fails("empty.msh", msh_bytes(0, 0, {}, {}), "empty .msh");
    std::string nan = msh_bytes(1, 1, {Vec3(NAN, 0.0f, 0.0f)}, {0, 0, 0});
    fails("nan.msh", nan, "not finite");
    Diagnostics e;
    CHECK_FALSE(load_msh("/nonexistent-dir/nope.msh", e));
    CHECK(e.has_errors());
}

TEST_CASE("scn: fog maps to the global fog and fog=1 fills transparent interiors") {
    LoadResult r = load_scn(kData + "fog.scn");
    for (const Diagnostic& d : r.diagnostics.all()) UNSCOPED_INFO(format_diagnostic(d));
    REQUIRE(r.scene);
    const SceneDesc& s = *r.scene;
    // Mean free path 4, albedo fog_col: sigma_s = albedo / 4, sigma_a = (1 - albedo) / 4.
    REQUIRE(s.fog.enabled);
    CHECK(s.fog.medium.sigma_s.x == Approx(0.125f));
    CHECK(s.fog.medium.sigma_s.z == Approx(0.25f));
    CHECK(s.fog.medium.sigma_a.x == Approx(0.125f));
    CHECK(s.fog.medium.sigma_a.z == Approx(0.0f).margin(1e-7));
    CHECK(s.fog.medium.g == 0.0f);
    // The glass voxel gets a copy of its material with the fog inside; the other glass sphere
    // (fog=0) keeps the clear material; fog=1 on the opaque sphere warns.
    REQUIRE(s.objects.size() == 3);
    const MaterialDesc& inside = s.materials.at(static_cast<size_t>(s.objects[0].material));
    CHECK(inside.interior_scattering == s.fog.medium.sigma_s);
    // Absorption: the fog's on top of the glass's own tint (rgb 0.9, squared, per unit).
    const MaterialDesc& glass = s.materials[1];
    const float own = -std::log(glass.attenuation_color.x) / glass.attenuation_distance;
    CHECK(own > 0.0f);
    CHECK(-std::log(inside.attenuation_color.x) / inside.attenuation_distance == Approx(own + 0.125f));
    CHECK(s.objects[2].material == 1);
    CHECK(max_component(s.materials[1].interior_scattering) == 0.0f);
    CHECK(find_diag(r, Severity::Warning, "not transparent"));
}
