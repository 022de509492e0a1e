// glTF importer on malformed input: errors name the file, nothing crashes.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/loaders/gltf_loader.h"
#include "gltf_test_util.h"

using namespace ptcr;
using namespace ptcr::gltf_test;
using json = nlohmann::json;
namespace fs = std::filesystem;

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

TEST_CASE("gltf: a model larger than the memory budget is refused before decoding", "[gltf][malformed][memory]") {
    auto dir = temp_dir("budget");
    Gltf g = triangle_gltf();
    std::string path = g.write(dir, "tri");
    GltfOptions tight;
    tight.memory_budget = 100;  // bytes: less than one triangle's decoded size
    LoadResult r = load_gltf(path, tight);
    INFO(all_text(r));
    CHECK(has(r, Severity::Error, {path, "needs about", "available"}));
    CHECK_FALSE(r.scene);
    GltfOptions roomy;
    roomy.memory_budget = 1 << 20;
    LoadResult ok = load_gltf(path, roomy);
    REQUIRE(ok.scene);
    CHECK(ok.scene->objects.size() == 1);
}
