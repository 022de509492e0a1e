// Tests for the Wavefront OBJ + MTL importer (engine/loaders/obj_loader.cpp). Every input is
// written by the test into its own temporary directory; nothing depends on files outside it.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "engine/loaders/obj_loader.h"
#include "engine/scene_loader.h"
#include "obj_test_util.h"

using namespace ptcr;
using namespace ptcr::obj_test;

namespace {

const ObjectDesc* object_named(const SceneDesc& s, const std::string& name) {
    for (const ObjectDesc& o : s.objects)
        if (o.name == name) return &o;
    return nullptr;
}

bool approx(const Vec3& a, const Vec3& b, float eps = 1e-5f) { return glm::length(a - b) <= eps; }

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

TEST_CASE("obj: a model larger than the memory budget is refused before parsing", "[obj][memory]") {
    TempDir dir;
    const std::string path = dir.write("big.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    LoadResult r = load_obj(path, 64);  // bytes: less than three vertices
    INFO(dump(r));
    REQUIRE(r.diagnostics.has_errors());
    const std::string msg = r.diagnostics.all().front().message;
    CHECK(r.diagnostics.all().front().loc.file == path);
    CHECK(msg.find("3 vertices and 1 faces") != std::string::npos);
    CHECK(msg.find("needs about") != std::string::npos);
    CHECK_FALSE(r.scene);
    LoadResult ok = load_obj(path, 1 << 20);
    REQUIRE(ok.scene);
    CHECK(ok.scene->objects.size() == 1);
}
