// Native scene format: invalid JSON, wrong types, bad values, unknown keys, bad indices and
// unreadable files are diagnostics on their line, never crashes.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "engine/loaders/native_scene.h"
#include "engine/scene_loader.h"
#include "native_test_util.h"

using namespace ptcr;
using namespace ptcr::native_test;
namespace fs = std::filesystem;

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
