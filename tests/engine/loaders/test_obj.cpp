// Tests for the Wavefront OBJ + MTL importer (engine/loaders/obj_loader.cpp). Every input is
// written by the test into its own temporary directory; nothing depends on files outside it.
#include <stb_image_write.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/loaders/obj_loader.h"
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
                ("ptcr_obj_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    /// Writes `text` to `name` (subdirectories created) and returns its path.
    std::string write(const std::string& name, const std::string& text) const {
        fs::path p = path_ / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    fs::path path() const { return path_; }

  private:
    fs::path path_;
};

size_t triangle_count(const SceneDesc& s) {
    size_t n = 0;
    for (const MeshDesc& m : s.meshes) n += m.indices.size() / 3;
    return n;
}

/// The first diagnostic of `sev` whose message contains `text`, or null.
const Diagnostic* find_diag(const LoadResult& r, Severity sev, const std::string& text) {
    for (const Diagnostic& d : r.diagnostics.all())
        if (d.severity == sev && d.message.find(text) != std::string::npos) return &d;
    return nullptr;
}

std::string dump(const LoadResult& r) {
    std::string s;
    for (const Diagnostic& d : r.diagnostics.all()) s += format_diagnostic(d) + "\n";
    return s;
}

const ObjectDesc* object_named(const SceneDesc& s, const std::string& name) {
    for (const ObjectDesc& o : s.objects)
        if (o.name == name) return &o;
    return nullptr;
}

const MaterialDesc& material_named(const SceneDesc& s, const std::string& name) {
    for (const MaterialDesc& m : s.materials)
        if (m.name == name) return m;
    FAIL("no material " << name);
    return s.materials.front();
}

/// Loads one OBJ with its MTL (written as "m.mtl" next to it when `mtl` is not empty).
LoadResult load_text(const TempDir& dir, const std::string& obj, const std::string& mtl = "",
                     const std::string& name = "model.obj") {
    if (!mtl.empty()) dir.write("m.mtl", mtl);
    return load_obj(dir.write(name, obj));
}

/// Writes a w x h PNG with `c` channels, every pixel `px`.
std::string write_png(const TempDir& dir, const std::string& name, int w, int h, int c,
                      std::vector<uint8_t> px) {
    std::vector<uint8_t> data;
    for (int i = 0; i < w * h; ++i) data.insert(data.end(), px.begin(), px.end());
    std::string path = (dir.path() / name).string();
    REQUIRE(stbi_write_png(path.c_str(), w, h, c, data.data(), w * c));
    return path;
}

bool approx(const Vec3& a, const Vec3& b, float eps = 1e-5f) { return glm::length(a - b) <= eps; }

const std::string kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

}  // namespace

TEST_CASE("obj: quads and n-gons are triangulated", "[obj]") {
    TempDir dir;
    LoadResult r = load_text(dir,
                             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"  // quad
                             "f 1 2 3 4\n"
                             "v 2 0 0\nv 3 0 0\nv 3.5 1 0\nv 2.5 2 0\nv 1.5 1 0\n"  // pentagon
                             "f 5 6 7 8 9\n"
                             "v 0 0 1\nv 1 0 1\nv 0 1 1\n"
                             "f 10 11 12\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    CHECK(r.diagnostics.all().empty());
    const SceneDesc& s = *r.scene;
    CHECK(s.name == "model");
    CHECK(s.cameras.empty());
    REQUIRE(s.objects.size() == 1);
    CHECK(triangle_count(s) == 2 + 3 + 1);
    const MeshDesc& m = s.meshes[static_cast<size_t>(s.objects[0].mesh)];
    CHECK(m.positions.size() == 12);  // each corner once
    CHECK(m.normals.size() == 12);
    CHECK(m.uvs.empty());
    for (uint32_t i : m.indices) CHECK(i < m.positions.size());
    // All faces lie in z = const planes facing +z (counter-clockwise seen from +z).
    for (const Vec3& n : m.normals) CHECK(approx(n, Vec3(0, 0, 1)));
    CHECK(s.objects[0].transform == Mat4d(1.0));
    CHECK(s.objects[0].material == -1);
}

TEST_CASE("obj: negative (relative) indices", "[obj]") {
    TempDir dir;
    LoadResult r = load_text(dir,
                             "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"
                             "v 5 0 0\nv 6 0 0\nv 5 1 0\nv 6 1 0\nf -4 -3 -1 -2\n"
                             "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\nf -7/-3/-1 -6/-2/-1 -5/-1/-1\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    CHECK(triangle_count(*r.scene) == 1 + 2 + 1);
    const MeshDesc& m = r.scene->meshes[0];
    // The quad uses the last four positions, x >= 5.
    for (size_t t = 3; t < 9; ++t) CHECK(m.positions[m.indices[t]].x >= 5.0f);
    // The last face is the first triangle again, with texcoords and a normal.
    const uint32_t* last = &m.indices[9];
    CHECK(m.positions[last[0]] == Vec3(0, 0, 0));
    CHECK(m.positions[last[2]] == Vec3(0, 1, 0));
    REQUIRE(m.uvs.size() == m.positions.size());
    CHECK(m.uvs[last[1]] == Vec2(1.0f, 1.0f));  // vt 1 0, flipped
}

TEST_CASE("obj: groups and usemtl give one object per (shape, material)", "[obj]") {
    TempDir dir;
    const std::string mtl = "newmtl red\nKd 1 0 0\n\nnewmtl blue\nKd 0 0 1\n";
    LoadResult r = load_text(dir,
                             "mtllib m.mtl\n" + kTri +
                                 "v 0 0 1\n"
                                 "g wall\nusemtl red\nf 1 2 3\nusemtl blue\nf 1 2 4\nf 2 3 4\n"
                                 "o box\nusemtl red\nf 1 3 4\n",
                             mtl);
    REQUIRE(r.scene);
    INFO(dump(r));
    CHECK(r.diagnostics.all().empty());
    const SceneDesc& s = *r.scene;
    REQUIRE(s.materials.size() == 2);
    REQUIRE(s.objects.size() == 3);
    const ObjectDesc* a = object_named(s, "wall/red");
    const ObjectDesc* b = object_named(s, "wall/blue");
    const ObjectDesc* c = object_named(s, "box/red");
    REQUIRE(a);
    REQUIRE(b);
    REQUIRE(c);
    CHECK(s.materials[static_cast<size_t>(a->material)].name == "red");
    CHECK(s.materials[static_cast<size_t>(b->material)].name == "blue");
    CHECK(c->material == a->material);
    // Each object has its own mesh, with only its faces and vertices.
    CHECK(a->mesh != b->mesh);
    CHECK(b->mesh != c->mesh);
    CHECK(s.meshes[static_cast<size_t>(a->mesh)].indices.size() == 3);
    CHECK(s.meshes[static_cast<size_t>(b->mesh)].indices.size() == 6);
    CHECK(s.meshes[static_cast<size_t>(b->mesh)].positions.size() == 4);
    CHECK(s.meshes[static_cast<size_t>(c->mesh)].positions.size() == 3);
    CHECK(s.meshes[static_cast<size_t>(a->mesh)].name == "wall/red");
    CHECK(material_named(s, "blue").base_color == Vec3(0, 0, 1));
}

TEST_CASE("obj: texture coordinates are flipped to the top-left origin", "[obj]") {
    TempDir dir;
    LoadResult r = load_text(dir, kTri + "vt 0.25 0.1\nvt 0.5 0.75\nvt 1 1\nf 1/1 2/2 3/3\n");
    REQUIRE(r.scene);
    const MeshDesc& m = r.scene->meshes[0];
    REQUIRE(m.uvs.size() == 3);
    for (size_t k = 0; k < 3; ++k) {
        const Vec3 p = m.positions[m.indices[k]];
        const Vec2 uv = m.uvs[m.indices[k]];
        if (p == Vec3(0, 0, 0)) CHECK(glm::length(uv - Vec2(0.25f, 0.9f)) < 1e-6f);
        if (p == Vec3(1, 0, 0)) CHECK(glm::length(uv - Vec2(0.5f, 0.25f)) < 1e-6f);
        if (p == Vec3(0, 1, 0)) CHECK(glm::length(uv - Vec2(1.0f, 0.0f)) < 1e-6f);
    }
}

TEST_CASE("obj: vertices are de-duplicated per index triple", "[obj]") {
    TempDir dir;
    SECTION("shared positions without attributes") {
        LoadResult r = load_text(dir, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
        REQUIRE(r.scene);
        CHECK(r.scene->meshes[0].positions.size() == 4);
    }
    SECTION("a texture seam splits a position") {
        LoadResult r =
            load_text(dir,
                      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0.5 0.5\n"
                      "f 1/1 2/2 3/3\nf 1/4 3/3 4/4\n");
        REQUIRE(r.scene);
        const MeshDesc& m = r.scene->meshes[0];
        CHECK(m.positions.size() == 5);  // position 1 appears with vt 1 and vt 4
        // Generated normals are shared across the seam (smoothing is by position).
        for (const Vec3& n : m.normals) CHECK(approx(n, Vec3(0, 0, 1)));
    }
    SECTION("a large grid keeps exactly one vertex per position") {
        const int n = 120;
        std::string obj;
        for (int y = 0; y <= n; ++y)
            for (int x = 0; x <= n; ++x)
                obj += "v " + std::to_string(x) + " " + std::to_string(y) + " 0\n";
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                int a = y * (n + 1) + x + 1;
                obj += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " +
                       std::to_string(a + n + 2) + " " + std::to_string(a + n + 1) + "\n";
            }
        LoadResult r = load_text(dir, obj);
        REQUIRE(r.scene);
        CHECK(triangle_count(*r.scene) == size_t(2 * n * n));
        CHECK(r.scene->meshes[0].positions.size() == size_t((n + 1) * (n + 1)));
    }
}

TEST_CASE("obj: normals given are used, missing ones generated", "[obj]") {
    TempDir dir;
    SECTION("given normals, normalised") {
        LoadResult r = load_text(dir, kTri + "vn 0 0 2\nvn 0 3 0\nf 1//1 2//1 3//2\n");
        REQUIRE(r.scene);
        const MeshDesc& m = r.scene->meshes[0];
        REQUIRE(m.normals.size() == 3);
        CHECK(m.positions.size() == 3);
        CHECK(approx(m.normals[m.indices[0]], Vec3(0, 0, 1)));
        CHECK(approx(m.normals[m.indices[2]], Vec3(0, 1, 0)));
    }
    SECTION("generated normals follow the winding") {
        LoadResult r = load_text(dir, kTri + "f 1 2 3\nv 0 0 5\nv 1 0 5\nv 0 1 5\nf 4 6 5\n");
        REQUIRE(r.scene);
        const MeshDesc& m = r.scene->meshes[0];
        CHECK(approx(m.normals[m.indices[0]], Vec3(0, 0, 1)));   // counter-clockwise from +z
        CHECK(approx(m.normals[m.indices[3]], Vec3(0, 0, -1)));  // clockwise
    }
    SECTION("smooth normals are area-weighted over faces sharing a position") {
        // A roof: a big face in the x = 0 plane and a small one in the y = 0 plane.
        LoadResult r = load_text(dir, "v 0 0 0\nv 0 0 1\nv 0 2 0\nv 1 0 0\nf 1 2 3\nf 1 4 2\n");
        REQUIRE(r.scene);
        const MeshDesc& m = r.scene->meshes[0];
        CHECK(m.positions.size() == 4);
        // Face normals: cross((0,0,1),(0,2,0)) = (-2,0,0); cross((1,0,0),(0,0,1)) = (0,-1,0).
        const Vec3 expect = glm::normalize(Vec3(-2, -1, 0));
        for (size_t i = 0; i < m.positions.size(); ++i)
            if (m.positions[i] == Vec3(0, 0, 0)) CHECK(approx(m.normals[i], expect));
    }
    SECTION("smoothing groups separate and flat faces are not smoothed") {
        const std::string geo = "v 0 0 0\nv 0 0 1\nv 0 1 0\nv 1 0 0\n";
        LoadResult groups = load_text(dir, geo + "s 1\nf 1 2 3\ns 2\nf 1 4 2\n");
        REQUIRE(groups.scene);
        const MeshDesc& g = groups.scene->meshes[0];
        CHECK(g.positions.size() == 6);  // the shared edge is split between the groups
        for (size_t t = 0; t < 3; ++t) CHECK(approx(g.normals[g.indices[t]], Vec3(-1, 0, 0)));
        for (size_t t = 3; t < 6; ++t) CHECK(approx(g.normals[g.indices[t]], Vec3(0, -1, 0)));

        LoadResult same = load_text(dir, geo + "s 3\nf 1 2 3\nf 1 4 2\n");
        REQUIRE(same.scene);
        CHECK(same.scene->meshes[0].positions.size() == 4);

        LoadResult off = load_text(dir, geo + "s 1\nf 1 2 3\ns off\nf 1 4 2\n");
        REQUIRE(off.scene);
        const MeshDesc& o = off.scene->meshes[0];
        CHECK(o.positions.size() == 6);
        for (size_t t = 3; t < 6; ++t) CHECK(approx(o.normals[o.indices[t]], Vec3(0, -1, 0)));
    }
    SECTION("unusable normals are replaced by generated ones") {
        LoadResult r = load_text(dir, kTri + "vn 0 0 0\nf 1//1 2//1 3//1\n");
        REQUIRE(r.scene);
        CHECK(find_diag(r, Severity::Warning, "normal"));
        for (const Vec3& n : r.scene->meshes[0].normals) CHECK(approx(n, Vec3(0, 0, 1)));
    }
}

TEST_CASE("obj: MTL values map to the material model", "[obj]") {
    TempDir dir;
    const std::string mtl =
        "newmtl plain\nKd 0.5 0.25 0.125\n"
        "newmtl light\nKd 0.8 0.8 0.8\nKe 17 12 4\n"
        "newmtl shiny\nKd 0.2 0.2 0.2\nKs 0.5 0.5 0.5\nNs 98\nNi 1.33\n"
        "newmtl pbr\nKd 0.9 0.1 0.1\nNs 10\nPr 0.3\nPm 0.7\nPc 0.5\nPcr 0.2\nPs 0.4\naniso 0.5\n"
        "newmtl fade\nd 0.25\n"
        "newmtl fade_tr\nTr 0.75\n"
        "newmtl bright\nKd 1.5 -1 0.5\n"
        "newmtl glass\nKd 0 0 0\nKs 1 1 1\nTf 0.9 1 0.9\nNi 1.5\nillum 7\nd 0.1\n"
        "newmtl max_opaque\nKd 0.5 0.5 0.5\nTf 1 1 1\nNi 1.5\nillum 2\n"
        "newmtl odd\nTr 1\nNi 0.001\n";
    std::string obj = "mtllib m.mtl\n" + kTri;
    for (const char* name : {"plain", "light", "shiny", "pbr", "fade", "fade_tr", "bright", "glass",
                             "max_opaque", "odd"})
        obj += std::string("usemtl ") + name + "\nf 1 2 3\n";
    LoadResult r = load_text(dir, obj, mtl);
    REQUIRE(r.scene);
    INFO(dump(r));
    const SceneDesc& s = *r.scene;
    CHECK(s.objects.size() == 10);

    const MaterialDesc& plain = material_named(s, "plain");
    CHECK(plain.base_color == Vec3(0.5f, 0.25f, 0.125f));
    CHECK(plain.specular == 0.0f);
    CHECK(plain.emission == Vec3(0.0f));
    CHECK(plain.alpha_mode == AlphaMode::Opaque);
    CHECK(plain.ior == 1.5f);  // no Ni: PTCR's default, not tinyobjloader's 1

    const MaterialDesc& light = material_named(s, "light");
    CHECK(light.emission == Vec3(17, 12, 4));
    CHECK_FALSE(light.two_sided_emission);

    const MaterialDesc& shiny = material_named(s, "shiny");
    CHECK(shiny.specular == Approx(0.5f));
    CHECK(shiny.specular_color == Vec3(1.0f));
    CHECK(shiny.roughness == Approx(std::sqrt(2.0f / 100.0f)));
    CHECK(shiny.ior == Approx(1.33f));

    const MaterialDesc& pbr = material_named(s, "pbr");
    CHECK(pbr.roughness == Approx(0.3f));  // Pr wins over Ns
    CHECK(pbr.metallic == Approx(0.7f));
    CHECK(pbr.clearcoat == Approx(0.5f));
    CHECK(pbr.clearcoat_roughness == Approx(0.2f));
    CHECK(pbr.sheen_color == Vec3(0.4f));

    const MaterialDesc& fade = material_named(s, "fade");
    CHECK(fade.alpha == Approx(0.25f));
    CHECK(fade.alpha_mode == AlphaMode::Blend);
    const MaterialDesc& fade_tr = material_named(s, "fade_tr");
    CHECK(fade_tr.alpha == Approx(0.25f));  // Tr = 1 - d
    CHECK(fade_tr.alpha_mode == AlphaMode::Blend);

    const MaterialDesc& bright = material_named(s, "bright");
    CHECK(bright.base_color == Vec3(1.0f, 0.0f, 0.5f));
    const Diagnostic* clamp = find_diag(r, Severity::Warning, "'bright': Kd clamped");
    REQUIRE(clamp);
    CHECK(clamp->loc.file.find("m.mtl") != std::string::npos);
    CHECK(clamp->loc.line == 25);

    const MaterialDesc& glass = material_named(s, "glass");
    CHECK(glass.transmission == 1.0f);
    CHECK(glass.specular == 1.0f);
    CHECK(glass.ior == Approx(1.5f));
    CHECK(glass.base_color == Vec3(0.9f, 1.0f, 0.9f));  // the Tf filter
    CHECK(glass.alpha == 1.0f);                         // transmission, not cut-out

    const MaterialDesc& opaque = material_named(s, "max_opaque");
    CHECK(opaque.transmission == 0.0f);  // Tf 1 1 1 + Ni is the 3ds Max default, not glass

    const MaterialDesc& odd = material_named(s, "odd");
    CHECK(odd.alpha == 1.0f);  // Tr 1 read as opacity, not as an invisible material
    CHECK(odd.alpha_mode == AlphaMode::Opaque);
    CHECK(odd.ior == 1.5f);
    CHECK(find_diag(r, Severity::Warning, "'odd': Tr 1 would make the material invisible"));
    CHECK(find_diag(r, Severity::Warning, "is not a usable index of refraction"));
}

TEST_CASE("obj: the Cornell box's Ke emitter and embree's Ka convention", "[obj]") {
    TempDir dir;
    LoadResult ke =
        load_text(dir, "mtllib m.mtl\n" + kTri + "usemtl light\nf 1 2 3\n",
                  "newmtl light\nKa 0.78 0.78 0.78\nKd 0.78 0.78 0.78\nKs 0 0 0\nKe 17 12 4\n");
    REQUIRE(ke.scene);
    CHECK(ke.scene->materials[0].emission == Vec3(17, 12, 4));
    CHECK(ke.scene->materials[0].specular == 0.0f);
    CHECK(ke.scene->materials[0].roughness == 1.0f);

    LoadResult ka = load_text(dir, "mtllib m.mtl\n" + kTri + "usemtl light\nf 1 2 3\n",
                              "newmtl light\nKa 20 20 20\nKd 1 1 1\n");
    REQUIRE(ka.scene);
    CHECK(ka.scene->materials[0].emission == Vec3(20.0f));
    CHECK(find_diag(ka, Severity::Warning, "Ka above 1 read as emission"));
}

TEST_CASE("obj: a missing MTL file warns and falls back to the default material", "[obj]") {
    TempDir dir;
    LoadResult r = load_text(dir, "mtllib nowhere.mtl\n" + kTri + "usemtl red\nf 1 2 3\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    const Diagnostic* d = find_diag(r, Severity::Warning, "nowhere.mtl");
    REQUIRE(d);
    CHECK(d->loc.line == 1);
    CHECK(find_diag(r, Severity::Warning, "red"));
    REQUIRE(r.scene->objects.size() == 1);
    CHECK(r.scene->objects[0].material == -1);  // the renderer's default grey diffuse
    CHECK(r.scene->materials.empty());
    CHECK(triangle_count(*r.scene) == 1);
}

TEST_CASE("obj: every MTL of one mtllib statement is loaded, relative to the OBJ", "[obj]") {
    TempDir dir;
    dir.write("mats/a.mtl", "newmtl a\nKd 1 0 0\n");
    dir.write("mats/b.mtl", "newmtl b\nKd 0 1 0\n");
    LoadResult r = load_obj(dir.write("model.obj", "mtllib mats/a.mtl mats/b.mtl\n" + kTri +
                                                       "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 2\n"));
    REQUIRE(r.scene);
    INFO(dump(r));
    CHECK(r.diagnostics.all().empty());
    CHECK(r.scene->materials.size() == 2);
    CHECK(r.scene->objects.size() == 2);
}

TEST_CASE("obj: textures resolve next to the MTL; missing ones become placeholders", "[obj]") {
    TempDir dir;
    dir.write("mats/m.mtl",
              "newmtl t\nKd 0.5 0.5 0.5\nmap_Kd -s 2 3 1 -o 0.5 0.25 0 tex/missing.png\n"
              "map_Ke glow.png\nnorm -bm 0.5 n.png\nmap_Pr rough.png\nmap_Pm metal.png\n"
              "map_Ks spec.png\n");
    LoadResult r =
        load_obj(dir.write("model.obj", "mtllib mats/m.mtl\n" + kTri + "usemtl t\nf 1 2 3\n"));
    REQUIRE(r.scene);  // still loads
    INFO(dump(r));
    const SceneDesc& s = *r.scene;
    const MaterialDesc& m = material_named(s, "t");
    REQUIRE(m.base_color_texture.present());
    CHECK(m.base_color == Vec3(0.5f));
    const TextureDesc& t = s.textures[static_cast<size_t>(m.base_color_texture.texture)];
    const Image& img = s.images[static_cast<size_t>(t.image)];
    CHECK(img.name == (dir.path() / "mats/tex/missing.png").lexically_normal().string());
    const Image placeholder = make_missing_texture_image("x");
    CHECK(img.width == placeholder.width);
    CHECK(img.u8 == placeholder.u8);
    const Diagnostic* d = find_diag(r, Severity::Warning, "tex/missing.png");
    REQUIRE(d);
    CHECK(d->loc.line == 3);
    // -s and -o in bottom-left UVs become a top-left transform: v' = s v + (1 - s - o).
    CHECK(m.base_color_texture.transform.scale == Vec2(2.0f, 3.0f));
    CHECK(m.base_color_texture.transform.offset.x == Approx(0.5f));
    CHECK(m.base_color_texture.transform.offset.y == Approx(1.0f - 3.0f - 0.25f));

    CHECK(m.emissive_texture.present());
    CHECK(m.emission == Vec3(1.0f));  // map_Ke without Ke
    REQUIRE(m.normal_texture.present());
    CHECK(m.normal_texture.scale == Approx(0.5f));
    REQUIRE(m.metallic_roughness_texture.present());
    CHECK(m.roughness == 1.0f);
    CHECK(m.metallic == 1.0f);
    const TextureDesc& mr = s.textures[static_cast<size_t>(m.metallic_roughness_texture.texture)];
    CHECK(s.images[static_cast<size_t>(mr.image)].channels == 3);
    CHECK(find_diag(r, Severity::Warning, "map_Ks not supported"));
}

TEST_CASE("obj: map_d becomes the base colour alpha (cut-out)", "[obj]") {
    TempDir dir;
    LoadResult r =
        load_text(dir, "mtllib m.mtl\n" + kTri + "usemtl leaf\nf 1 2 3\nusemtl veil\nf 1 3 2\n",
                  "newmtl leaf\nmap_Kd leaf.png\nmap_d -clamp on leaf_mask.png\n"
                  "newmtl veil\nd 0.5\nmap_d mask.png\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    const SceneDesc& s = *r.scene;
    const MaterialDesc& leaf = material_named(s, "leaf");
    CHECK(leaf.alpha_mode == AlphaMode::Mask);
    REQUIRE(leaf.base_color_texture.present());
    CHECK(leaf.base_color == Vec3(1.0f));  // map_Kd without Kd: the texture unmodulated
    const Image& img = s.images[static_cast<size_t>(
        s.textures[static_cast<size_t>(leaf.base_color_texture.texture)].image)];
    CHECK(img.channels == 4);
    const MaterialDesc& veil = material_named(s, "veil");
    CHECK(veil.alpha_mode == AlphaMode::Blend);
    CHECK(veil.alpha == Approx(0.5f));
    CHECK(veil.base_color_texture.present());
}

TEST_CASE("obj: real texture files are decoded and packed", "[obj]") {
    TempDir dir;
    write_png(dir, "albedo.png", 2, 2, 3, {200, 100, 50});
    write_png(dir, "mask.png", 4, 4, 1, {77});
    write_png(dir, "rough.png", 2, 2, 1, {64});
    write_png(dir, "metal.png", 4, 4, 3, {255, 255, 255});
    write_png(dir, "bumpy_normals.png", 4, 4, 3, {128, 128, 255});
    write_png(dir, "height.png", 4, 4, 1, {128});
    LoadResult r =
        load_text(dir, "mtllib m.mtl\n" + kTri + "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 2\n",
                  "newmtl a\nKd 1 1 1\nmap_Kd albedo.png\nmap_d mask.png\n"
                  "map_Pr rough.png\nmap_Pm metal.png\nmap_Bump bumpy_normals.png\n"
                  "newmtl b\nmap_Bump height.png\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    const SceneDesc& s = *r.scene;
    auto image_of = [&](const TextureSlot& slot) -> const Image& {
        REQUIRE(slot.present());
        return s.images[static_cast<size_t>(s.textures[static_cast<size_t>(slot.texture)].image)];
    };
    const MaterialDesc& a = material_named(s, "a");
    const Image& base = image_of(a.base_color_texture);  // albedo RGB + mask as alpha
    REQUIRE(base.channels == 4);
    CHECK(base.width == 4);
    CHECK(base.u8[0] == 200);
    CHECK(base.u8[1] == 100);
    CHECK(base.u8[2] == 50);
    CHECK(base.u8[3] == 77);
    CHECK(a.alpha_mode == AlphaMode::Mask);
    const Image& mr = image_of(a.metallic_roughness_texture);  // G = roughness, B = metallic
    REQUIRE(mr.channels == 3);
    CHECK(mr.width == 4);
    CHECK(mr.u8[1] == 64);
    CHECK(mr.u8[2] == 255);
    const Image& normal = image_of(a.normal_texture);  // looks like a normal map: used
    CHECK(normal.width == 4);
    CHECK(normal.u8[2] == 255);
    CHECK_FALSE(material_named(s, "b").normal_texture.present());  // grey: a height map
    CHECK(find_diag(r, Severity::Warning, "'height.png' is a height (bump) map"));
    for (const Image& img : s.images) CHECK(img.name.find("height.png") == std::string::npos);
    CHECK_FALSE(find_diag(r, Severity::Warning, "placeholder"));
}

TEST_CASE("obj: bump maps are ignored unless they are normal maps", "[obj]") {
    TempDir dir;
    LoadResult r =
        load_text(dir, "mtllib m.mtl\n" + kTri + "usemtl h\nf 1 2 3\nusemtl n\nf 1 3 2\n",
                  "newmtl h\nmap_Bump height.png\nnewmtl n\nmap_Bump -bm 0.8 brick_normal.png\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    CHECK_FALSE(material_named(*r.scene, "h").normal_texture.present());
    CHECK(find_diag(r, Severity::Warning, "bump mapping is not supported"));
    const MaterialDesc& n = material_named(*r.scene, "n");
    REQUIRE(n.normal_texture.present());
    CHECK(n.normal_texture.scale == Approx(0.8f));
}

TEST_CASE("obj: malformed statements and bad indices give diagnostics, not crashes", "[obj]") {
    TempDir dir;
    SECTION("zero and non-numeric indices") {
        LoadResult r =
            load_text(dir, kTri + "f 1 2 3\nf 0 1 2\nf 1 x 3\nhello world\nf 1 2 3 # comment\n");
        REQUIRE(r.scene);
        INFO(dump(r));
        CHECK(triangle_count(*r.scene) == 2);
        const Diagnostic* d = find_diag(r, Severity::Warning, "zero or non-numeric index");
        REQUIRE(d);
        CHECK(d->loc.line == 5);
        CHECK(d->message.find("2 face") != std::string::npos);
    }
    SECTION("out-of-range indices") {
        LoadResult r =
            load_text(dir, kTri +
                               "f 1 2 3\nf 1 2 99\nf -9 1 2\nf 1 2 3 4 5 6\nvt 0 0\nf 1/7 2/1 3/1\n"
                               "vn 0 0 1\nf 1//5 2//1 3//1\n");
        REQUIRE(r.scene);
        INFO(dump(r));
        const Diagnostic* d = find_diag(r, Severity::Warning, "out-of-range vertex indices");
        REQUIRE(d);
        CHECK(d->loc.line == 5);
        CHECK(find_diag(r, Severity::Warning, "texture coordinate index"));
        CHECK(find_diag(r, Severity::Warning, "normal index"));
        const MeshDesc& m = r.scene->meshes[0];
        for (uint32_t i : m.indices) CHECK(i < m.positions.size());
        CHECK(triangle_count(*r.scene) >= 3);
    }
    SECTION("a quad with an out-of-range index") {
        LoadResult r = load_text(dir, kTri + "f 1 2 3\nf 1 2 3 50\n");
        REQUIRE(r.scene);
        INFO(dump(r));
        CHECK(triangle_count(*r.scene) == 1);
        const Diagnostic* d = find_diag(r, Severity::Warning, "1 face with out-of-range");
        REQUIRE(d);
        CHECK(d->loc.line == 5);
    }
    SECTION("missing coordinates and degenerate faces") {
        LoadResult r = load_text(dir, kTri + "v 1 1\nf 1 2 3\nf 1 2\nf 2 3 4\n");
        REQUIRE(r.scene);
        INFO(dump(r));
        const Diagnostic* d = find_diag(r, Severity::Warning, "fewer than 3 coordinates");
        REQUIRE(d);
        CHECK(d->loc.line == 4);
        CHECK(find_diag(r, Severity::Warning, "fewer than 3 vertices"));
        CHECK(triangle_count(*r.scene) == 2);
    }
    SECTION("CRLF line endings keep line numbers") {
        LoadResult r = load_text(dir, "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\nf 0 1 2\r\n");
        REQUIRE(r.scene);
        const Diagnostic* d = find_diag(r, Severity::Warning, "zero or non-numeric index");
        REQUIRE(d);
        CHECK(d->loc.line == 5);
    }
}

TEST_CASE("obj: NaN and infinite coordinates skip the faces that use them", "[obj]") {
    TempDir dir;
    LoadResult r = load_text(dir, kTri +
                                      "v nan 0 0\nv 1e999 0 0\nv 0 inf 1\n"
                                      "f 1 2 3\nf 1 2 4\nf 5 2 3\nf 1 6 2\nf 3 2 1\n");
    REQUIRE(r.scene);
    INFO(dump(r));
    CHECK(triangle_count(*r.scene) == 2);
    const Diagnostic* v =
        find_diag(r, Severity::Warning, "3 vertices have NaN, infinite or non-numeric");
    REQUIRE(v);
    CHECK(v->loc.line == 4);
    CHECK(find_diag(r, Severity::Warning, "3 faces skipped"));
    for (const Vec3& p : r.scene->meshes[0].positions) CHECK(is_finite(p));
}

TEST_CASE("obj: files without faces are errors with a clear message", "[obj]") {
    TempDir dir;
    SECTION("empty") {
        LoadResult r = load_text(dir, "");
        CHECK_FALSE(r.scene);
        const Diagnostic* d = find_diag(r, Severity::Error, "empty file");
        REQUIRE(d);
        CHECK(d->loc.file.find("model.obj") != std::string::npos);
    }
    SECTION("comments only") {
        LoadResult r = load_text(dir, "# nothing\n\n   \n");
        CHECK_FALSE(r.scene);
        CHECK(find_diag(r, Severity::Error, "empty file"));
    }
    SECTION("vertices only") {
        LoadResult r = load_text(dir, kTri);
        CHECK_FALSE(r.scene);
        CHECK(find_diag(r, Severity::Error, "no faces (3 vertices only)"));
    }
    SECTION("all faces unusable") {
        LoadResult r = load_text(dir, "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        CHECK_FALSE(r.scene);
        CHECK(find_diag(r, Severity::Error, "no usable faces"));
    }
    SECTION("not a file") {
        LoadResult r = load_obj(dir.path().string());
        CHECK_FALSE(r.scene);
        CHECK(r.diagnostics.has_errors());
    }
}

TEST_CASE("obj: vertex colours and the scene loader dispatch", "[obj]") {
    TempDir dir;
    const std::string path =
        dir.write("Colored Thing.OBJ", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 2\nf 1 2 3\n");
    LoadResult r = load_scene(path);
    REQUIRE(r.scene);
    INFO(dump(r));
    CHECK(r.scene->name == "Colored Thing");
    const MeshDesc& m = r.scene->meshes[0];
    REQUIRE(m.colors.size() == 3);
    for (size_t i = 0; i < 3; ++i) {
        if (m.positions[i] == Vec3(0, 1, 0)) CHECK(m.colors[i] == Vec4(0, 0, 1, 1));  // clamped
        if (m.positions[i] == Vec3(0, 0, 0)) CHECK(m.colors[i] == Vec4(1, 0, 0, 1));
    }
}
