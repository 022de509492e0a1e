// Tests for the glTF 2.0 importer. Test files are generated into a temporary folder by a small
// builder (JSON through nlohmann, binary data as data URIs, external .bin files or a GLB
// assembled here), so every case states exactly the bytes it feeds the importer.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/loaders/gltf_loader.h"
#include "engine/scene_loader.h"
#include "gltf_test_util.h"

using namespace ptcr;
using namespace ptcr::gltf_test;
using json = nlohmann::json;

namespace {

Vec3d world(const SceneDesc& s, size_t object, size_t vertex) {
    const ObjectDesc& o = s.objects[object];
    return transform_point(o.transform,
                           Vec3d(s.meshes[static_cast<size_t>(o.mesh)].positions[vertex]));
}

}  // namespace

// --- Geometry ------------------------------------------------------------------------------

TEST_CASE("gltf: indexed and non-indexed triangles", "[gltf]") {
    auto dir = temp_dir("triangle");
    for (int ctype : {kU8, kU16, kU32, 0}) {
        INFO("index type " << ctype);
        std::string path = triangle_gltf(ctype).write(dir, "tri" + std::to_string(ctype));
        LoadResult r = load_gltf(path);
        INFO(all_text(r));
        REQUIRE(r.scene);
        REQUIRE(count(r, Severity::Error) == 0);
        const SceneDesc& s = *r.scene;
        CHECK(s.name == "tri" + std::to_string(ctype));
        REQUIRE(s.objects.size() == 1);
        REQUIRE(s.meshes.size() == 1);
        CHECK(s.objects[0].shape == ShapeKind::Mesh);
        const MeshDesc& m = s.meshes[0];
        REQUIRE(m.indices.size() == 3);
        // No normals in the file: flat normals, vertices unshared (3 per triangle).
        REQUIRE(m.positions.size() == 3);
        REQUIRE(m.normals.size() == 3);
        for (int k = 0; k < 3; ++k) {
            Vec3 p = m.positions[m.indices[static_cast<size_t>(k)]];
            CHECK(near(p, Vec3(kTriangle[3 * k], kTriangle[3 * k + 1], kTriangle[3 * k + 2])));
            CHECK(near(m.normals[static_cast<size_t>(k)], Vec3(0, 0, 1)));
        }
        CHECK(s.cameras.empty());
    }
}

TEST_CASE("gltf: external buffer, data URI and GLB give the same scene", "[gltf]") {
    auto dir = temp_dir("containers");
    Gltf g = triangle_gltf(kU32);
    for (Container c : {Container::DataUri, Container::External, Container::Glb}) {
        std::string path = g.write(dir, "tri" + std::to_string(int(c)), c);
        LoadResult r = load_scene(path);  // through the dispatcher: .gltf and .glb
        // The dispatcher adds a note (and a daylight sky) for models without lights.
        REQUIRE(r.diagnostics.all().size() == 1);
        CHECK(r.diagnostics.all()[0].severity == Severity::Info);
        CHECK(r.scene->background.kind == BackgroundDesc::Kind::Sky);
        CHECK(r.scene->background.color == Vec3(1.0f));
        CHECK(r.scene->sun.enabled);
        CHECK(has_default_model_lighting(*r.scene));
        SceneDesc moved = *r.scene;  // an edited sun is the user's: kept when the map changes
        moved.sun.elevation_deg += 1.0f;
        CHECK_FALSE(has_default_model_lighting(moved));
        r.diagnostics = Diagnostics{};
        INFO(path << "\n" << all_text(r));
        REQUIRE(r.scene);
        CHECK(r.diagnostics.all().empty());
        REQUIRE(r.scene->meshes.size() == 1);
        CHECK(r.scene->meshes[0].positions[1] == Vec3(1, 0, 0));
    }
}

TEST_CASE("gltf: GLB with an image in a buffer view", "[gltf]") {
    auto dir = temp_dir("glb_image");
    Gltf g = triangle_gltf();
    std::vector<uint8_t> png = tiny_png();
    int bv = g.view(g.append(png.data(), png.size()), png.size());
    g.push("images", {{"bufferView", bv}, {"mimeType", "image/png"}});
    g.push("textures", {{"source", 0}});
    g.push("materials", {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
    g.j["meshes"][0]["primitives"][0]["material"] = 0;
    LoadResult r = load_gltf(g.write(dir, "img", Container::Glb));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    REQUIRE(r.scene->images.size() == 1);
    const Image& img = r.scene->images[0];
    CHECK(img.width == 2);
    CHECK(img.height == 1);
    REQUIRE(img.u8.size() >= 6);
    CHECK(img.u8[0] == 255);
    CHECK(img.u8[static_cast<size_t>(img.channels)] == 0);
    CHECK(img.u8[static_cast<size_t>(img.channels) + 1] == 255);
    REQUIRE(r.scene->textures.size() == 1);
    CHECK(r.scene->materials[0].base_color_texture.texture == 0);
}

TEST_CASE("gltf: node TRS, matrix and hierarchy compose parent * child", "[gltf]") {
    auto dir = temp_dir("nodes");
    Gltf g = triangle_gltf();
    const double s = std::sqrt(0.5);
    // child: rotate 90 degrees about Z, scale 2; parent: translate (10, 0, 0).
    int child =
        g.node({{"mesh", 0}, {"rotation", {0, 0, s, s}}, {"scale", {2, 2, 2}}, {"name", "child"}});
    int parent = g.node({{"translation", {10, 0, 0}}, {"children", {child}}});
    // matrix node (column-major): translate (0, 5, 0), mirror X (negative determinant).
    int mat = g.node({{"mesh", 0}, {"matrix", {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 5, 0, 1}}});
    g.scene({parent, mat});
    LoadResult r = load_gltf(g.write(dir, "nodes"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    const SceneDesc& sc = *r.scene;
    REQUIRE(sc.objects.size() == 2);
    CHECK(sc.meshes.size() == 1);  // both nodes instance one MeshDesc
    CHECK(sc.objects[0].mesh == sc.objects[1].mesh);
    CHECK(sc.objects[0].name == "child");
    // (1,0,0) -> scale (2,0,0) -> rotate (0,2,0) -> translate (10,2,0)
    CHECK(near(world(sc, 0, 1), Vec3d(10, 2, 0)));
    CHECK(near(world(sc, 0, 2), Vec3d(8, 0, 0)));
    CHECK(near(world(sc, 1, 1), Vec3d(-1, 5, 0)));
    CHECK(glm::determinant(Mat3d(sc.objects[1].transform)) < 0.0);
}

TEST_CASE("gltf: triangle strips and fans become lists with the same winding", "[gltf]") {
    auto dir = temp_dir("strips");
    Gltf g;
    // A strip zig-zagging along +Y, and a fan around the origin; all faces point to +Z.
    int strip = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0}, "VEC3");
    int fan = g.floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 1, 0}, "VEC3");
    g.mesh(json::array({{{"attributes", {{"POSITION", strip}}}, {"mode", 5}},
                        {{"attributes", {{"POSITION", fan}}}, {"mode", 6}}}));
    g.scene({g.node({{"mesh", 0}})});
    LoadResult r = load_gltf(g.write(dir, "strips"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    REQUIRE(r.scene->meshes.size() == 2);
    for (size_t k = 0; k < 2; ++k) {
        const MeshDesc& m = r.scene->meshes[k];
        REQUIRE(m.indices.size() == 9);  // 5 vertices: 3 triangles
        for (size_t t = 0; t < 3; ++t) {
            Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                 c = m.positions[m.indices[3 * t + 2]];
            CHECK(glm::cross(b - a, c - a).z > 0.0f);
        }
    }
    // Fan triangles are (v1, v2, v0), (v2, v3, v0), ... per the spec.
    const MeshDesc& f = r.scene->meshes[1];
    CHECK(f.positions[f.indices[2]] == Vec3(0, 0, 0));
    CHECK(f.positions[f.indices[0]] == Vec3(1, 0, 0));
}

TEST_CASE("gltf: points and lines are skipped with a warning, triangles kept", "[gltf]") {
    auto dir = temp_dir("lines");
    Gltf g;
    int pos = g.floats(kTriangle, "VEC3");
    g.mesh(json::array({{{"attributes", {{"POSITION", pos}}}, {"mode", 1}},
                        {{"attributes", {{"POSITION", pos}}}, {"mode", 0}},
                        {{"attributes", {{"POSITION", pos}}}}}));
    g.scene({g.node({{"mesh", 0}})});
    std::string path = g.write(dir, "lines");
    LoadResult r = load_gltf(path);
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(has(r, Severity::Warning, {path, "meshes[0].primitives[0]", "LINES"}));
    CHECK(has(r, Severity::Warning, {path, "meshes[0].primitives[1]", "POINTS"}));
    CHECK(count(r, Severity::Error) == 0);
    CHECK(r.scene->objects.size() == 1);
}

TEST_CASE("gltf: sparse accessors substitute values", "[gltf]") {
    auto dir = temp_dir("sparse");
    Gltf g;
    int base_view = g.view(g.append(kTriangle.data(), 36), 36);
    std::vector<uint16_t> idx = {2};
    std::vector<float> val = {0, 7, 0};
    int iv = g.view(g.append(idx.data(), 2), 2);
    int vv = g.view(g.append(val.data(), 12), 12);
    json sparse = {{"count", 1},
                   {"indices", {{"bufferView", iv}, {"componentType", kU16}}},
                   {"values", {{"bufferView", vv}}}};
    int a = g.accessor(base_view, kF32, 3, "VEC3");
    g.j["accessors"][a]["sparse"] = sparse;
    // Without a bufferView the base is all zeros.
    int z = g.accessor(-1, kF32, 3, "VEC3");
    g.j["accessors"][z]["sparse"] = sparse;
    g.mesh(json::array(
        {{{"attributes", {{"POSITION", a}}}}, {{"attributes", {{"POSITION", a}, {"NORMAL", z}}}}}));
    g.scene({g.node({{"mesh", 0}})});
    LoadResult r = load_gltf(g.write(dir, "sparse"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(count(r, Severity::Error) == 0);
    REQUIRE(r.scene->meshes.size() == 2);
    CHECK(r.scene->meshes[0].positions[2] == Vec3(0, 7, 0));
    CHECK(r.scene->meshes[0].positions[1] == Vec3(1, 0, 0));
    CHECK(r.scene->meshes[1].normals[0] == Vec3(0, 0, 0));
    CHECK(r.scene->meshes[1].normals[2] == Vec3(0, 7, 0));
}

TEST_CASE("gltf: normalized integer attributes", "[gltf]") {
    auto dir = temp_dir("normalized");
    Gltf g;
    int pos = g.floats(kTriangle, "VEC3");
    int uv8 = g.data(std::vector<uint8_t>{0, 255, 128, 0, 255, 255}, kU8, "VEC2", true);
    int uv16 = g.data(std::vector<uint16_t>{0, 65535, 32768, 0, 65535, 65535}, kU16, "VEC2", true);
    // BYTE: -128 and -127 both map to -1 (spec: max(c / 127, -1)); SHORT likewise.
    int n8 = g.data(std::vector<int8_t>{0, 0, 127, 0, 0, -128, 0, 0, -127}, kI8, "VEC3", true);
    int c16 =
        g.data(std::vector<int16_t>{32767, 0, 0, 32767, 0, -32768, 0, 32767, 0, 0, 32767, 16384},
               kI16, "VEC4", true);
    g.mesh({{"attributes",
             {{"POSITION", pos},
              {"TEXCOORD_0", uv8},
              {"TEXCOORD_1", uv16},
              {"NORMAL", n8},
              {"COLOR_0", c16}}}});
    g.scene({g.node({{"mesh", 0}})});
    LoadResult r = load_gltf(g.write(dir, "normalized"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(count(r, Severity::Error) == 0);
    const MeshDesc& m = r.scene->meshes[0];
    REQUIRE(m.uvs.size() == 3);
    CHECK(m.uvs[0] == Vec2(0.0f, 1.0f));
    CHECK(m.uvs[1].x == Approx(128.0 / 255.0));
    CHECK(m.uvs[2] == Vec2(1.0f, 1.0f));
    REQUIRE(m.uvs1.size() == 3);
    CHECK(m.uvs1[1].x == Approx(32768.0 / 65535.0));
    REQUIRE(m.normals.size() == 3);
    CHECK(m.normals[0] == Vec3(0, 0, 1));
    CHECK(m.normals[1] == Vec3(0, 0, -1));
    CHECK(m.normals[2] == Vec3(0, 0, -1));
    REQUIRE(m.colors.size() == 3);
    CHECK(m.colors[0] == Vec4(1, 0, 0, 1));
    CHECK(m.colors[1] == Vec4(0, -1, 0, 1));
    CHECK(m.colors[2].w == Approx(16384.0 / 32767.0));
}

TEST_CASE("gltf: interleaved attributes with byteStride", "[gltf]") {
    auto dir = temp_dir("stride");
    Gltf g;
    // position (12 bytes), normal (12), uv (8): stride 32
    std::vector<float> v;
    for (int i = 0; i < 3; ++i) {
        v.insert(v.end(), {kTriangle[3 * i], kTriangle[3 * i + 1], kTriangle[3 * i + 2]});
        v.insert(v.end(), {0.0f, 0.0f, 1.0f});
        v.insert(v.end(), {0.25f * float(i), 0.5f});
    }
    int bv = g.view(g.append(v.data(), v.size() * 4), v.size() * 4, 32);
    int pos = g.accessor(bv, kF32, 3, "VEC3", 0);
    int nrm = g.accessor(bv, kF32, 3, "VEC3", 12);
    int uv = g.accessor(bv, kF32, 3, "VEC2", 24);
    g.mesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}}});
    g.scene({g.node({{"mesh", 0}})});
    LoadResult r = load_gltf(g.write(dir, "stride"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    const MeshDesc& m = r.scene->meshes[0];
    REQUIRE(m.positions.size() == 3);
    CHECK(m.positions[2] == Vec3(0, 1, 0));
    CHECK(m.normals[2] == Vec3(0, 0, 1));
    CHECK(m.uvs[2] == Vec2(0.5f, 0.5f));
}

TEST_CASE("gltf: missing normals are generated flat, vertices unshared", "[gltf]") {
    auto dir = temp_dir("flat");
    Gltf g;
    // Two triangles sharing an edge, folded 90 degrees: one faces +Z, the other +Y.
    int pos = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -1}, "VEC3");
    int idx = g.data(std::vector<uint16_t>{0, 1, 2, 0, 1, 3}, kU16, "SCALAR");
    g.mesh({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
    g.scene({g.node({{"mesh", 0}})});
    LoadResult r = load_gltf(g.write(dir, "flat"));
    REQUIRE(r.scene);
    const MeshDesc& m = r.scene->meshes[0];
    REQUIRE(m.positions.size() == 6);
    REQUIRE(m.normals.size() == 6);
    for (size_t k = 0; k < 3; ++k) {
        CHECK(near(m.normals[m.indices[k]], Vec3(0, 0, 1)));
        CHECK(near(m.normals[m.indices[3 + k]], Vec3(0, 1, 0)));
    }
}

namespace {
/// Two quads in the XY plane sharing the edge x = 1; u = x on the left, mirrored (u = 2 - x)
/// on the right, v = 1 - y. The material has a normal map, so tangents must be generated.
Gltf mirrored_quads() {
    Gltf g;
    int pos = g.floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 2, 1, 0}, "VEC3");
    int nrm = g.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
    int uv = g.floats({0, 1, 1, 1, 1, 0, 0, 0, 0, 1, 0, 0}, "VEC2");
    int idx = g.data(std::vector<uint16_t>{0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2}, kU16, "SCALAR");
    g.push("images", {{"uri", "data:image/png;base64," + base64(tiny_png())}});
    g.push("textures", {{"source", 0}});
    g.push("materials", {{"normalTexture", {{"index", 0}}}});
    g.mesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}},
            {"indices", idx},
            {"material", 0}});
    g.scene({g.node({{"mesh", 0}})});
    return g;
}
}  // namespace

TEST_CASE("gltf: tangents generated for normal maps, mirrored UVs get w = -1", "[gltf]") {
    auto dir = temp_dir("tangents");
    LoadResult r = load_gltf(mirrored_quads().write(dir, "tangents"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    const MeshDesc& m = r.scene->meshes[0];
    REQUIRE(m.tangents.size() == m.positions.size());
    // The two shared vertices are split: one copy per handedness.
    CHECK(m.positions.size() == 8);
    for (size_t c = 0; c < 12; ++c) {
        const Vec4 t = m.tangents[m.indices[c]];
        const bool right = c >= 6;
        INFO("corner " << c);
        CHECK(t.w == (right ? -1.0f : 1.0f));
        CHECK(near(Vec3(t), Vec3(right ? -1.0f : 1.0f, 0.0f, 0.0f), 1e-5f));
        CHECK(std::fabs(glm::dot(Vec3(t), m.normals[m.indices[c]])) < 1e-6f);
    }
    // Authored tangents are kept as they are.
    Gltf g = mirrored_quads();
    int tan =
        g.floats({0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1}, "VEC4");
    g.j["meshes"][0]["primitives"][0]["attributes"]["TANGENT"] = tan;
    LoadResult r2 = load_gltf(g.write(dir, "authored"));
    REQUIRE(r2.scene);
    CHECK(r2.scene->meshes[0].positions.size() == 6);
    CHECK(r2.scene->meshes[0].tangents[4] == Vec4(0, 1, 0, 1));
}

TEST_CASE("gltf: EXT_mesh_gpu_instancing gives one object per instance", "[gltf]") {
    auto dir = temp_dir("instancing");
    Gltf g = triangle_gltf();
    int t = g.floats({0, 0, 0, 5, 0, 0, 0, 0, 5}, "VEC3");
    int sc = g.floats({1, 1, 1, 2, 2, 2, 1, 1, 1}, "VEC3");
    g.j["nodes"][0]["translation"] = {0, 1, 0};
    g.j["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"] = {{"TRANSLATION", t},
                                                                              {"SCALE", sc}};
    g.j["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
    LoadResult r = load_gltf(g.write(dir, "instancing"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    REQUIRE(r.scene->objects.size() == 3);
    CHECK(r.scene->meshes.size() == 1);
    CHECK(near(world(*r.scene, 0, 1), Vec3d(1, 1, 0)));
    CHECK(near(world(*r.scene, 1, 1), Vec3d(7, 1, 0)));
    CHECK(near(world(*r.scene, 2, 2), Vec3d(0, 2, 5)));
}

TEST_CASE("gltf: scene selection", "[gltf]") {
    auto dir = temp_dir("scenes");
    Gltf g = triangle_gltf();
    g.node({{"mesh", 0}, {"translation", {0, 0, 3}}});
    g.node({{"mesh", 0}, {"translation", {0, 0, 4}}});
    g.j["scenes"] = json::array({{{"nodes", {0}}}, {{"nodes", {1, 2}}}});
    g.j["scene"] = 1;
    std::string path = g.write(dir, "scenes");
    LoadResult def = load_gltf(path);
    REQUIRE(def.scene);
    CHECK(def.scene->objects.size() == 2);
    GltfOptions o;
    o.scene = 0;
    LoadResult first = load_gltf(path, o);
    REQUIRE(first.scene);
    CHECK(first.scene->objects.size() == 1);
    o.scene = 7;
    LoadResult bad = load_gltf(path, o);
    CHECK_FALSE(bad.scene);
    CHECK(has(bad, Severity::Error, {path, "scene 7"}));
}

TEST_CASE("gltf: skins and animations are ignored with one note", "[gltf]") {
    auto dir = temp_dir("skins");
    Gltf g = triangle_gltf();
    int ibm = g.floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, "MAT4");
    g.j["skins"] = json::array({{{"joints", {0}}, {"inverseBindMatrices", ibm}}});
    g.j["nodes"][0]["skin"] = 0;
    g.j["animations"] = json::array({{{"channels", json::array()}, {"samplers", json::array()}}});
    LoadResult r = load_gltf(g.write(dir, "skins"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(count(r, Severity::Info) == 1);
    CHECK(count(r, Severity::Warning) + count(r, Severity::Error) == 0);
    CHECK(r.scene->objects.size() == 1);
}
