// Tests for the glTF 2.0 importer. Test files are generated into a temporary folder by a small
// builder (JSON through nlohmann, binary data as data URIs, external .bin files or a GLB
// assembled here), so every case states exactly the bytes it feeds the importer.
#include <stb_image_write.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/loaders/gltf_loader.h"
#include "engine/scene_loader.h"

using namespace ptcr;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr int kI8 = 5120, kU8 = 5121, kI16 = 5122, kU16 = 5123, kU32 = 5125, kF32 = 5126;

/// This run's scratch folder, removed when the test program exits.
struct TempRoot {
    fs::path path = fs::temp_directory_path() / ("ptcr_gltf_tests_" + std::to_string(getpid()));
    ~TempRoot() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

fs::path temp_dir(const std::string& name) {
    static TempRoot root;
    fs::path d = root.path / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::string base64(const std::vector<uint8_t>& b) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string s;
    for (size_t i = 0; i < b.size(); i += 3) {
        uint32_t v = uint32_t(b[i]) << 16;
        if (i + 1 < b.size()) v |= uint32_t(b[i + 1]) << 8;
        if (i + 2 < b.size()) v |= b[i + 2];
        s += t[(v >> 18) & 63];
        s += t[(v >> 12) & 63];
        s += i + 1 < b.size() ? t[(v >> 6) & 63] : '=';
        s += i + 2 < b.size() ? t[v & 63] : '=';
    }
    return s;
}

void write_bytes(const fs::path& p, const std::vector<uint8_t>& b) {
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

void put32(std::vector<uint8_t>& v, uint32_t x) {
    for (int i = 0; i < 4; ++i) v.push_back(static_cast<uint8_t>(x >> (8 * i)));
}

/// A GLB container: 12-byte header, JSON chunk (space padded), BIN chunk (zero padded).
std::vector<uint8_t> make_glb(std::string text, std::vector<uint8_t> bin) {
    while (text.size() % 4) text.push_back(' ');
    while (bin.size() % 4) bin.push_back(0);
    std::vector<uint8_t> out;
    const size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
    out.insert(out.end(), {'g', 'l', 'T', 'F'});
    put32(out, 2);
    put32(out, static_cast<uint32_t>(total));
    put32(out, static_cast<uint32_t>(text.size()));
    put32(out, 0x4E4F534Au);
    out.insert(out.end(), text.begin(), text.end());
    if (!bin.empty()) {
        put32(out, static_cast<uint32_t>(bin.size()));
        put32(out, 0x004E4942u);
        out.insert(out.end(), bin.begin(), bin.end());
    }
    return out;
}

/// A 2x1 RGB PNG: red, then green.
std::vector<uint8_t> tiny_png() {
    const uint8_t px[6] = {255, 0, 0, 0, 255, 0};
    std::vector<uint8_t> out;
    stbi_write_png_to_func(
        [](void* ctx, void* data, int size) {
            auto* v = static_cast<std::vector<uint8_t>*>(ctx);
            v->insert(v->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
        },
        &out, 2, 1, 3, px, 6);
    return out;
}

enum class Container { DataUri, External, Glb };

int components(const std::string& type) {
    return type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "MAT4" ? 16 : 4;
}

/// Builds a glTF document and its single binary buffer.
struct Gltf {
    json j = {{"asset", {{"version", "2.0"}}}};
    std::vector<uint8_t> bin;

    size_t append(const void* p, size_t n) {
        while (bin.size() % 4) bin.push_back(0);
        const size_t off = bin.size();
        const auto* b = static_cast<const uint8_t*>(p);
        bin.insert(bin.end(), b, b + n);
        return off;
    }
    int push(const char* array, json v) {
        j[array].push_back(std::move(v));
        return static_cast<int>(j[array].size()) - 1;
    }
    int view(size_t off, size_t len, int stride = 0) {
        json v = {{"buffer", 0}, {"byteOffset", off}, {"byteLength", len}};
        if (stride) v["byteStride"] = stride;
        return push("bufferViews", v);
    }
    int accessor(int bv, int ctype, size_t count, const std::string& type, size_t offset = 0,
                 bool normalized = false) {
        json a = {{"componentType", ctype}, {"count", count}, {"type", type}};
        if (bv >= 0) {
            a["bufferView"] = bv;
            a["byteOffset"] = offset;
        }
        if (normalized) a["normalized"] = true;
        return push("accessors", a);
    }
    template <typename T>
    int data(const std::vector<T>& v, int ctype, const std::string& type, bool normalized = false) {
        const size_t off = append(v.data(), v.size() * sizeof(T));
        const int bv = view(off, v.size() * sizeof(T));
        return accessor(bv, ctype, v.size() / static_cast<size_t>(components(type)), type, 0,
                        normalized);
    }
    int floats(const std::vector<float>& v, const std::string& type) { return data(v, kF32, type); }
    int mesh(json prims) {
        if (!prims.is_array()) prims = json::array({prims});
        return push("meshes", {{"primitives", prims}});
    }
    int node(json n) { return push("nodes", std::move(n)); }
    void scene(std::vector<int> roots) {
        j["scenes"] = json::array({{{"nodes", roots}}});
        j["scene"] = 0;
    }

    std::string write(const fs::path& dir, const std::string& name,
                      Container c = Container::DataUri) const {
        json doc = j;
        if (!bin.empty()) {
            json buf = {{"byteLength", bin.size()}};
            if (c == Container::DataUri)
                buf["uri"] = "data:application/octet-stream;base64," + base64(bin);
            if (c == Container::External) {
                buf["uri"] = name + ".bin";
                write_bytes(dir / (name + ".bin"), bin);
            }
            doc["buffers"] = json::array({buf});
        }
        fs::path p = dir / (name + (c == Container::Glb ? ".glb" : ".gltf"));
        if (c == Container::Glb)
            write_bytes(p, make_glb(doc.dump(), bin));
        else
            std::ofstream(p) << doc.dump(2);
        return p.string();
    }
};

/// One triangle in the XY plane, counter-clockwise seen from +Z: (0,0,0), (1,0,0), (0,1,0).
const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

/// A scene with one node showing one triangle (indexed with `ctype`, or not when 0).
Gltf triangle_gltf(int ctype = kU16) {
    Gltf g;
    json prim = {{"attributes", {{"POSITION", g.floats(kTriangle, "VEC3")}}}};
    if (ctype == kU8) prim["indices"] = g.data(std::vector<uint8_t>{0, 1, 2}, kU8, "SCALAR");
    if (ctype == kU16) prim["indices"] = g.data(std::vector<uint16_t>{0, 1, 2}, kU16, "SCALAR");
    if (ctype == kU32) prim["indices"] = g.data(std::vector<uint32_t>{0, 1, 2}, kU32, "SCALAR");
    g.mesh(prim);
    g.scene({g.node({{"mesh", 0}})});
    return g;
}

std::string all_text(const LoadResult& r) {
    std::string s;
    for (const Diagnostic& d : r.diagnostics.all()) s += format_diagnostic(d) + "\n";
    return s;
}

/// A diagnostic of severity `s` whose formatted text contains every one of `needles`.
bool has(const LoadResult& r, Severity s, std::initializer_list<std::string> needles) {
    for (const Diagnostic& d : r.diagnostics.all()) {
        if (d.severity != s) continue;
        const std::string text = format_diagnostic(d);
        bool all = true;
        for (const std::string& n : needles) all = all && text.find(n) != std::string::npos;
        if (all) return true;
    }
    return false;
}

size_t count(const LoadResult& r, Severity s) {
    size_t n = 0;
    for (const Diagnostic& d : r.diagnostics.all()) n += d.severity == s;
    return n;
}

Vec3d world(const SceneDesc& s, size_t object, size_t vertex) {
    const ObjectDesc& o = s.objects[object];
    return transform_point(o.transform,
                           Vec3d(s.meshes[static_cast<size_t>(o.mesh)].positions[vertex]));
}

bool near(const Vec3d& a, const Vec3d& b, double eps = 1e-6) { return glm::length(a - b) < eps; }
bool near(const Vec3& a, const Vec3& b, float eps = 1e-6f) { return glm::length(a - b) < eps; }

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

// --- Materials, textures, cameras, lights --------------------------------------------------

TEST_CASE("gltf: default material follows glTF, not MaterialDesc", "[gltf]") {
    auto dir = temp_dir("default_material");
    Gltf g = triangle_gltf();
    g.push("materials", json::object());  // every property at its glTF default
    g.mesh({{"attributes", {{"POSITION", 0}}}, {"material", 0}});
    g.node({{"mesh", 1}});
    g.j["scenes"][0]["nodes"].push_back(1);
    LoadResult r = load_gltf(g.write(dir, "defaults"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    REQUIRE(r.scene->objects.size() == 2);
    for (const ObjectDesc& o : r.scene->objects) {
        REQUIRE(o.material >= 0);
        const MaterialDesc& m = r.scene->materials[static_cast<size_t>(o.material)];
        CHECK(m.base_color == Vec3(1.0f));
        CHECK(m.alpha == 1.0f);
        CHECK(m.metallic == 1.0f);
        CHECK(m.roughness == 1.0f);
        CHECK(m.specular == 1.0f);
        CHECK(m.specular_color == Vec3(1.0f));
        CHECK(m.ior == 1.5f);
        CHECK(m.emission == Vec3(0.0f));
        CHECK(m.alpha_mode == AlphaMode::Opaque);
        CHECK_FALSE(m.double_sided);
        CHECK_FALSE(m.unlit);
        CHECK(m.transmission == 0.0f);
        CHECK(std::isinf(m.attenuation_distance));
    }
}

TEST_CASE("gltf: material mapping with every supported extension", "[gltf]") {
    auto dir = temp_dir("materials");
    Gltf g = triangle_gltf();
    g.push("images", {{"uri", "data:image/png;base64," + base64(tiny_png())}});
    g.push("textures", {{"source", 0}});
    const json tex = {{"index", 0}};
    g.push("materials", {{"name", "everything"},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.5, 0.25, 0.125, 0.75}},
                           {"metallicFactor", 0.3},
                           {"roughnessFactor", 0.6},
                           {"baseColorTexture", tex},
                           {"metallicRoughnessTexture", {{"index", 0}, {"texCoord", 1}}}}},
                         {"normalTexture", {{"index", 0}, {"scale", 0.8}}},
                         {"occlusionTexture", {{"index", 0}, {"strength", 0.4}}},
                         {"emissiveTexture", tex},
                         {"emissiveFactor", {1.0, 0.5, 0.25}},
                         {"alphaMode", "MASK"},
                         {"alphaCutoff", 0.3},
                         {"doubleSided", true},
                         {"extensions",
                          {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}},
                           {"KHR_materials_ior", {{"ior", 1.33}}},
                           {"KHR_materials_specular",
                            {{"specularFactor", 0.7},
                             {"specularColorFactor", {0.9, 0.8, 0.7}},
                             {"specularTexture", tex},
                             {"specularColorTexture", tex}}},
                           {"KHR_materials_transmission",
                            {{"transmissionFactor", 0.9}, {"transmissionTexture", tex}}},
                           {"KHR_materials_volume",
                            {{"thicknessFactor", 0.2},
                             {"thicknessTexture", tex},
                             {"attenuationDistance", 3.0},
                             {"attenuationColor", {0.9, 0.5, 0.1}}}},
                           {"KHR_materials_clearcoat",
                            {{"clearcoatFactor", 0.6},
                             {"clearcoatTexture", tex},
                             {"clearcoatRoughnessFactor", 0.2},
                             {"clearcoatRoughnessTexture", tex},
                             {"clearcoatNormalTexture", {{"index", 0}, {"scale", 0.5}}}}},
                           {"KHR_materials_sheen",
                            {{"sheenColorFactor", {0.3, 0.2, 0.1}},
                             {"sheenColorTexture", tex},
                             {"sheenRoughnessFactor", 0.4},
                             {"sheenRoughnessTexture", tex}}}}}});
    g.push("materials",
           {{"extensions", {{"KHR_materials_unlit", json::object()}}}, {"alphaMode", "BLEND"}});
    g.j["meshes"][0]["primitives"][0]["material"] = 0;
    g.j["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] =
        g.floats({0, 1, 1, 1, 0, 0}, "VEC2");
    g.mesh({{"attributes", {{"POSITION", 0}}}, {"material", 1}});
    g.j["scenes"][0]["nodes"].push_back(g.node({{"mesh", 1}}));
    g.j["extensionsUsed"] = {"KHR_materials_emissive_strength",
                             "KHR_materials_ior",
                             "KHR_materials_specular",
                             "KHR_materials_transmission",
                             "KHR_materials_volume",
                             "KHR_materials_clearcoat",
                             "KHR_materials_sheen",
                             "KHR_materials_unlit"};
    LoadResult r = load_gltf(g.write(dir, "materials"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    REQUIRE(r.scene->materials.size() == 2);
    const MaterialDesc& m = r.scene->materials[static_cast<size_t>(r.scene->objects[0].material)];
    CHECK(m.name == "everything");
    CHECK(near(m.base_color, Vec3(0.5f, 0.25f, 0.125f)));
    CHECK(m.alpha == 0.75f);
    CHECK(m.metallic == Approx(0.3f));
    CHECK(m.roughness == Approx(0.6f));
    CHECK(m.base_color_texture.texture == 0);
    CHECK(m.metallic_roughness_texture.texcoord == 1);
    CHECK(m.normal_texture.present());
    CHECK(m.normal_texture.scale == Approx(0.8f));
    CHECK(m.occlusion_texture.scale == Approx(0.4f));
    CHECK(m.emissive_texture.present());
    CHECK(near(m.emission, Vec3(4.0f, 2.0f, 1.0f)));
    CHECK(m.alpha_mode == AlphaMode::Mask);
    CHECK(m.alpha_cutoff == Approx(0.3f));
    CHECK(m.double_sided);
    CHECK(m.ior == Approx(1.33f));
    CHECK(m.specular == Approx(0.7f));
    CHECK(near(m.specular_color, Vec3(0.9f, 0.8f, 0.7f)));
    CHECK(m.specular_texture.present());
    CHECK(m.specular_color_texture.present());
    CHECK(m.transmission == Approx(0.9f));
    CHECK(m.transmission_texture.present());
    CHECK(m.thickness == Approx(0.2f));
    CHECK(m.thickness_texture.present());
    CHECK(m.attenuation_distance == Approx(3.0f));
    CHECK(near(m.attenuation_color, Vec3(0.9f, 0.5f, 0.1f)));
    CHECK(m.clearcoat == Approx(0.6f));
    CHECK(m.clearcoat_texture.present());
    CHECK(m.clearcoat_roughness == Approx(0.2f));
    CHECK(m.clearcoat_roughness_texture.present());
    CHECK(m.clearcoat_normal_texture.scale == Approx(0.5f));
    CHECK(near(m.sheen_color, Vec3(0.3f, 0.2f, 0.1f)));
    CHECK(m.sheen_color_texture.present());
    CHECK(m.sheen_roughness == Approx(0.4f));
    CHECK(m.sheen_roughness_texture.present());
    CHECK_FALSE(m.unlit);
    // One glTF texture used by every slot: one TextureDesc, one image.
    CHECK(r.scene->textures.size() == 1);
    CHECK(r.scene->images.size() == 1);
    const MaterialDesc& u = r.scene->materials[static_cast<size_t>(r.scene->objects[1].material)];
    CHECK(u.unlit);
    CHECK(u.alpha_mode == AlphaMode::Blend);
    CHECK(u.metallic == 1.0f);
    // The normal-mapped primitive got tangents; the unlit one needs none.
    const MeshDesc& mapped = r.scene->meshes[static_cast<size_t>(r.scene->objects[0].mesh)];
    CHECK(mapped.tangents.size() == mapped.positions.size());
    CHECK(r.scene->meshes[static_cast<size_t>(r.scene->objects[1].mesh)].tangents.empty());
}

TEST_CASE("gltf: KHR_texture_transform and samplers", "[gltf]") {
    auto dir = temp_dir("texture_transform");
    Gltf g = triangle_gltf();
    g.push("images", {{"uri", "data:image/png;base64," + base64(tiny_png())}});
    g.push("samplers", {{"magFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33648}});
    g.push("samplers", {{"magFilter", 9729}, {"wrapS", 10497}, {"wrapT", 33071}});
    g.push("textures", {{"source", 0}, {"sampler", 0}});
    g.push("textures", {{"source", 0}, {"sampler", 1}});
    g.push("textures", {{"source", 0}});
    json xf = {{"offset", {0.5, 0.25}}, {"rotation", 1.5}, {"scale", {2.0, 3.0}}, {"texCoord", 1}};
    g.push("materials",
           {{"pbrMetallicRoughness",
             {{"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", xf}}}}},
              {"metallicRoughnessTexture", {{"index", 1}}}}},
            {"emissiveTexture", {{"index", 2}, {"texCoord", 1}}}});
    g.j["meshes"][0]["primitives"][0]["material"] = 0;
    g.j["extensionsUsed"] = {"KHR_texture_transform"};
    LoadResult r = load_gltf(g.write(dir, "xform"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    const MaterialDesc& m = r.scene->materials[0];
    const TextureSlot& b = m.base_color_texture;
    CHECK(b.transform.offset == Vec2(0.5f, 0.25f));
    CHECK(b.transform.rotation == 1.5f);
    CHECK(b.transform.scale == Vec2(2.0f, 3.0f));
    CHECK(b.texcoord == 1);
    CHECK(m.metallic_roughness_texture.texcoord == 0);
    CHECK(m.metallic_roughness_texture.transform.scale == Vec2(1.0f));
    CHECK(m.emissive_texture.texcoord == 1);
    const auto& tex = r.scene->textures;
    REQUIRE(tex.size() == 3);
    const TextureDesc& t0 = tex[static_cast<size_t>(b.texture)];
    CHECK(t0.filter == FilterMode::Nearest);
    CHECK(t0.wrap_s == WrapMode::ClampToEdge);
    CHECK(t0.wrap_t == WrapMode::MirroredRepeat);
    const TextureDesc& t1 = tex[static_cast<size_t>(m.metallic_roughness_texture.texture)];
    CHECK(t1.filter == FilterMode::Linear);
    CHECK(t1.wrap_s == WrapMode::Repeat);
    CHECK(t1.wrap_t == WrapMode::ClampToEdge);
    const TextureDesc& t2 = tex[static_cast<size_t>(m.emissive_texture.texture)];
    CHECK(t2.filter == FilterMode::Linear);
    CHECK(t2.wrap_s == WrapMode::Repeat);
    CHECK(r.scene->images.size() == 1);  // three textures share one image
}

TEST_CASE("gltf: cameras from nodes", "[gltf]") {
    auto dir = temp_dir("cameras");
    Gltf g = triangle_gltf();
    // Centre the triangle's bounds on the origin so the target lands there.
    g.j["nodes"][0]["translation"] = {-0.5, -0.5, 0};
    g.push("cameras", {{"type", "perspective"},
                       {"name", "persp"},
                       {"perspective", {{"yfov", 0.8}, {"aspectRatio", 1.5}, {"znear", 0.1}}}});
    g.push("cameras",
           {{"type", "orthographic"},
            {"orthographic", {{"xmag", 3.0}, {"ymag", 2.0}, {"znear", 0.1}, {"zfar", 10}}}});
    const double s = std::sqrt(0.5);
    g.j["scenes"][0]["nodes"].push_back(g.node({{"camera", 0}, {"translation", {0, 0, 5}}}));
    // Rotated 90 degrees about Y: looks down -X.
    g.j["scenes"][0]["nodes"].push_back(g.node(
        {{"camera", 1}, {"name", "side"}, {"translation", {5, 0, 0}}, {"rotation", {0, s, 0, s}}}));
    LoadResult r = load_gltf(g.write(dir, "cameras"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    REQUIRE(r.scene->cameras.size() == 2);
    const CameraDesc& p = r.scene->cameras[0];
    CHECK(p.name == "persp");
    CHECK(near(p.position, Vec3d(0, 0, 5)));
    CHECK(near(p.target, Vec3d(0, 0, 0)));
    CHECK(near(p.up, Vec3d(0, 1, 0)));
    CHECK(p.vfov_deg == Approx(0.8 * 180.0 / 3.14159265358979323846));
    CHECK(p.aspect == Approx(1.5));
    CHECK_FALSE(p.orthographic);
    const CameraDesc& o = r.scene->cameras[1];
    CHECK(o.name == "side");
    CHECK(o.orthographic);
    CHECK(o.ortho_height == Approx(4.0));
    CHECK(o.aspect == Approx(1.5));
    CHECK(near(o.position, Vec3d(5, 0, 0)));
    CHECK(near(glm::normalize(o.target - o.position), Vec3d(-1, 0, 0)));
    CHECK(near(o.up, Vec3d(0, 1, 0)));
}

TEST_CASE("gltf: KHR_lights_punctual", "[gltf]") {
    auto dir = temp_dir("lights");
    Gltf g = triangle_gltf();
    g.j["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "spot"},
         {"name", "spot"},
         {"color", {1.0, 0.5, 0.25}},
         {"intensity", 20.0},
         {"range", 8.0},
         {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.5}}}},
        {{"type", "point"}, {"intensity", 3.0}},
        {{"type", "directional"}, {"intensity", 2.0}}};
    g.j["extensionsUsed"] = {"KHR_lights_punctual"};
    for (int i = 0; i < 3; ++i)
        g.j["scenes"][0]["nodes"].push_back(
            g.node({{"translation", {double(i), 2.0, 0.0}},
                    {"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}}));
    LoadResult r = load_gltf(g.write(dir, "lights"));
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    const auto& l = r.scene->lights;
    REQUIRE(l.size() == 3);
    CHECK(l[0].kind == LightDesc::Kind::Spot);
    CHECK(l[0].name == "spot");
    CHECK(l[0].color == Vec3(1.0f, 0.5f, 0.25f));
    CHECK(l[0].intensity == 20.0f);
    CHECK(l[0].range == 8.0f);
    CHECK(l[0].inner_cone == Approx(0.2f));
    CHECK(l[0].outer_cone == Approx(0.5f));
    CHECK(l[1].kind == LightDesc::Kind::Point);
    CHECK(l[1].range == 0.0f);
    CHECK(l[1].color == Vec3(1.0f));
    CHECK(near(transform_point(l[1].transform, Vec3d(0)), Vec3d(1, 2, 0)));
    CHECK(l[2].kind == LightDesc::Kind::Directional);
}

TEST_CASE("gltf: hand-written file with a camera and a light", "[gltf]") {
    const std::string path = std::string(PTCR_TEST_DATA) + "/gltf/quad_camera_light.gltf";
    LoadResult r = load_scene(path);
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(r.diagnostics.all().empty());
    const SceneDesc& s = *r.scene;
    CHECK(s.name == "quad_camera_light");
    REQUIRE(s.objects.size() == 1);
    CHECK(s.objects[0].name == "quad");
    CHECK(s.meshes[0].indices == std::vector<uint32_t>{0, 1, 2, 0, 2, 3});
    CHECK(s.materials[0].name == "red");
    CHECK(s.materials[0].metallic == 0.0f);
    REQUIRE(s.cameras.size() == 1);
    CHECK(s.cameras[0].name == "eye");
    CHECK(near(s.cameras[0].position, Vec3d(0, 0, 5)));
    CHECK(near(s.cameras[0].target, Vec3d(0, 0, 0)));
    CHECK(s.cameras[0].vfov_deg == Approx(0.5 * 180.0 / 3.14159265358979323846));
    CHECK(s.cameras[0].aspect == 0.0);
    REQUIRE(s.lights.size() == 1);
    CHECK(s.lights[0].name == "bulb");
    CHECK(near(transform_point(s.lights[0].transform, Vec3d(0)), Vec3d(0, 2, 1)));
}

// --- Malformed input: errors name the file, nothing crashes ---------------------------------

TEST_CASE("gltf: invalid JSON", "[gltf][malformed]") {
    auto dir = temp_dir("bad_json");
    std::string path = (dir / "bad.gltf").string();
    std::ofstream(path) << "{\n  \"asset\": {\"version\": \"2.0\"},\n  \"nodes\": [ {,\n}";
    LoadResult r = load_gltf(path);
    INFO(all_text(r));
    CHECK_FALSE(r.scene);
    CHECK(has(r, Severity::Error, {path, "invalid JSON"}));
    CHECK(r.diagnostics.all()[0].loc.line == 3);
    // Not even JSON, empty, and missing.
    std::ofstream(dir / "empty.gltf").flush();
    CHECK(has(load_gltf((dir / "empty.gltf").string()), Severity::Error, {"empty.gltf"}));
    CHECK(has(load_gltf((dir / "none.gltf").string()), Severity::Error, {"none.gltf"}));
    std::ofstream(dir / "noasset.gltf") << "{\"nodes\": []}";
    CHECK(has(load_gltf((dir / "noasset.gltf").string()), Severity::Error, {"noasset.gltf"}));
}

TEST_CASE("gltf: truncated and corrupt GLB", "[gltf][malformed]") {
    auto dir = temp_dir("bad_glb");
    std::string good = triangle_gltf().write(dir, "good", Container::Glb);
    std::ifstream in(good, std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
    for (size_t cut :
         {size_t(0), size_t(4), size_t(11), size_t(19), size_t(40), bytes.size() - 4}) {
        std::string path = (dir / ("cut" + std::to_string(cut) + ".glb")).string();
        write_bytes(path, std::vector<uint8_t>(bytes.begin(), bytes.begin() + long(cut)));
        LoadResult r = load_gltf(path);
        INFO(cut << ": " << all_text(r));
        CHECK_FALSE(r.scene);
        CHECK(has(r, Severity::Error, {path}));
    }
    std::vector<uint8_t> v1 = bytes;
    v1[4] = 1;  // container version 1
    write_bytes(dir / "v1.glb", v1);
    CHECK(has(load_gltf((dir / "v1.glb").string()), Severity::Error, {"v1.glb", "version 1"}));
    std::vector<uint8_t> big = bytes;
    big[21] = 0x7f;  // JSON chunk length far past the end
    write_bytes(dir / "big.glb", big);
    CHECK(has(load_gltf((dir / "big.glb").string()), Severity::Error, {"big.glb", "JSON chunk"}));
}

TEST_CASE("gltf: out-of-range index skips only its primitive", "[gltf][malformed]") {
    auto dir = temp_dir("bad_index");
    Gltf g;
    int pos = g.floats(kTriangle, "VEC3");
    int bad = g.data(std::vector<uint16_t>{0, 1, 3}, kU16, "SCALAR");
    g.mesh(json::array({{{"attributes", {{"POSITION", pos}}}, {"indices", bad}},
                        {{"attributes", {{"POSITION", pos}}}}}));
    g.scene({g.node({{"mesh", 0}})});
    std::string path = g.write(dir, "bad_index");
    LoadResult r = load_gltf(path);
    INFO(all_text(r));
    CHECK(has(r, Severity::Error, {path, "meshes[0].primitives[0].indices", "out of range"}));
    REQUIRE(r.scene);
    CHECK(r.scene->objects.size() == 1);
}

TEST_CASE("gltf: accessors past the end of their buffer", "[gltf][malformed]") {
    auto dir = temp_dir("bad_accessor");
    {
        Gltf g = triangle_gltf(0);
        g.j["accessors"][0]["count"] = 4;  // 48 bytes from a 36-byte view
        std::string path = g.write(dir, "count");
        LoadResult r = load_gltf(path);
        INFO(all_text(r));
        CHECK(has(r, Severity::Error,
                  {path, "attributes.POSITION", "accessors[0]", "bufferViews[0]"}));
    }
    {
        Gltf g = triangle_gltf(0);
        g.j["bufferViews"][0]["byteLength"] = 400;  // the view itself leaves the buffer
        std::string path = g.write(dir, "view");
        LoadResult r = load_gltf(path);
        INFO(all_text(r));
        CHECK(has(r, Severity::Error, {path, "extends past the end of buffers[0]"}));
    }
    {
        Gltf g = triangle_gltf(0);
        g.j["accessors"][0]["byteOffset"] = 32;
        std::string path = g.write(dir, "offset");
        CHECK(has(load_gltf(path), Severity::Error, {path, "accessors[0]"}));
    }
    {
        // The external .bin is shorter than its declared byteLength.
        Gltf g = triangle_gltf(0);
        std::string path = g.write(dir, "truncbin", Container::External);
        write_bytes(dir / "truncbin.bin", std::vector<uint8_t>(g.bin.begin(), g.bin.begin() + 20));
        LoadResult r = load_gltf(path);
        INFO(all_text(r));
        CHECK_FALSE(r.scene);
        CHECK(has(r, Severity::Error, {path}));
    }
}

TEST_CASE("gltf: absurd counts are refused before allocating", "[gltf][malformed]") {
    auto dir = temp_dir("absurd");
    for (bool with_view : {true, false}) {
        Gltf g = triangle_gltf();
        g.j["accessors"][0]["count"] = 2147483648ull;
        if (!with_view) g.j["accessors"][0].erase("bufferView");
        std::string path = g.write(dir, with_view ? "view" : "noview");
        LoadResult r = load_gltf(path);
        INFO(all_text(r));
        CHECK(has(r, Severity::Error, {path, "accessors[0]", "2147483648"}));
    }
    {
        Gltf g = triangle_gltf();
        g.j["accessors"][1]["count"] = 4294967295ull;  // indices
        std::string path = g.write(dir, "indices");
        CHECK(has(load_gltf(path), Severity::Error, {path, "indices"}));
    }
}

TEST_CASE("gltf: NaN positions reject their primitive", "[gltf][malformed]") {
    auto dir = temp_dir("nan");
    Gltf g;
    std::vector<float> p = kTriangle;
    p[4] = std::numeric_limits<float>::quiet_NaN();
    g.mesh({{"attributes", {{"POSITION", g.floats(p, "VEC3")}}}});
    g.scene({g.node({{"mesh", 0}})});
    std::string path = g.write(dir, "nan");
    LoadResult r = load_gltf(path);
    INFO(all_text(r));
    CHECK(
        has(r, Severity::Error, {path, "meshes[0].primitives[0].attributes.POSITION", "vertex 1"}));
    REQUIRE(r.scene);
    CHECK(r.scene->objects.empty());
}

TEST_CASE("gltf: cyclic nodes and shared children are cut", "[gltf][malformed]") {
    auto dir = temp_dir("cycles");
    Gltf g = triangle_gltf();
    g.j["nodes"][0]["children"] = {1};
    g.node({{"mesh", 0}, {"children", {0}}});  // 1 -> 0 -> 1 ...
    g.node({{"children", {1}}});               // 2 is a second parent of 1
    g.j["scenes"][0]["nodes"] = {0, 2};
    std::string path = g.write(dir, "cycle");
    LoadResult r = load_gltf(path);
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(has(r, Severity::Warning, {path, "nodes[1].children", "cycle"}));
    CHECK(has(r, Severity::Warning, {path, "nodes[2].children", "another parent"}));
    CHECK(r.scene->objects.size() == 2);
    // A node index that does not exist.
    g.j["scenes"][0]["nodes"] = {0, 99};
    path = g.write(dir, "missing_node");
    CHECK(has(load_gltf(path), Severity::Error, {path, "node 99"}));
}

TEST_CASE("gltf: required and used extensions", "[gltf][malformed]") {
    auto dir = temp_dir("extensions");
    Gltf g = triangle_gltf();
    g.j["extensionsUsed"] = {"KHR_draco_mesh_compression", "EXT_frobnicate"};
    g.j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    std::string path = g.write(dir, "required");
    LoadResult r = load_gltf(path);
    INFO(all_text(r));
    CHECK_FALSE(r.scene);
    CHECK(has(r, Severity::Error, {path, "KHR_draco_mesh_compression"}));
    g.j.erase("extensionsRequired");
    path = g.write(dir, "used");
    LoadResult u = load_gltf(path);
    INFO(all_text(u));
    REQUIRE(u.scene);
    CHECK(has(u, Severity::Info, {path, "EXT_frobnicate"}));
    CHECK(count(u, Severity::Error) + count(u, Severity::Warning) == 0);
}

TEST_CASE("gltf: missing buffer file is an error", "[gltf][malformed]") {
    auto dir = temp_dir("missing_bin");
    std::string path = triangle_gltf().write(dir, "nobin", Container::External);
    fs::remove(dir / "nobin.bin");
    LoadResult r = load_gltf(path);
    INFO(all_text(r));
    CHECK_FALSE(r.scene);
    CHECK(has(r, Severity::Error, {path, "nobin.bin"}));
}

TEST_CASE("gltf: missing or broken images give a warning and the placeholder",
          "[gltf][malformed]") {
    auto dir = temp_dir("missing_image");
    Gltf g = triangle_gltf();
    g.push("images", {{"uri", "textures/nope.png"}});
    const std::vector<uint8_t> junk = {1, 2, 3, 4, 5, 6, 7, 8};
    g.push("images", {{"bufferView", g.view(g.append(junk.data(), junk.size()), junk.size())},
                      {"mimeType", "image/png"}});
    g.push("textures", {{"source", 0}});
    g.push("textures", {{"source", 1}});
    g.push("materials", {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                         {"emissiveTexture", {{"index", 1}}}});
    g.j["meshes"][0]["primitives"][0]["material"] = 0;
    std::string path = g.write(dir, "noimage", Container::Glb);
    LoadResult r = load_gltf(path);
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(count(r, Severity::Error) == 0);
    CHECK(has(r, Severity::Warning, {path, "images[0]", "nope.png"}));
    CHECK(has(r, Severity::Warning, {path, "images[1]"}));
    REQUIRE(r.scene->images.size() == 2);
    for (const Image& img : r.scene->images) {
        CHECK(img.width == 8);
        CHECK(img.u8[0] == 255);  // magenta
        CHECK(img.u8[1] == 0);
    }
    CHECK(r.scene->objects.size() == 1);
}

TEST_CASE("gltf: bad references warn or fail without crashing", "[gltf][malformed]") {
    auto dir = temp_dir("bad_refs");
    Gltf g = triangle_gltf();
    g.j["meshes"][0]["primitives"][0]["material"] = 5;
    g.node({{"mesh", 9}});
    g.node({{"camera", 3}});
    g.j["scenes"][0]["nodes"] = {0, 1, 2};
    std::string path = g.write(dir, "refs");
    LoadResult r = load_gltf(path);
    INFO(all_text(r));
    REQUIRE(r.scene);
    CHECK(has(r, Severity::Warning, {path, "material 5"}));
    CHECK(has(r, Severity::Error, {path, "nodes[1].mesh", "mesh 9"}));
    CHECK(has(r, Severity::Warning, {path, "nodes[2].camera"}));
    CHECK(r.scene->objects.size() == 1);
}
