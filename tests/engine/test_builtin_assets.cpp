// The built-in scene registry (engine/builtin_scenes.cpp) and the scene files embedded from
// assets/scenes/: every file loads cleanly, every name resolves once, the order is fixed.
#include <catch2/catch.hpp>

#include <set>
#include <string>
#include <vector>

#include "engine/builtin_scenes.h"
#include "engine/loaders/native_scene.h"
#include "engine/scene_loader.h"

using namespace ptcr;

namespace {
std::string all_messages(const Diagnostics& d) {
    std::string s;
    for (const Diagnostic& x : d.all()) s += format_diagnostic(x) + "\n";
    return s;
}
}  // namespace

TEST_CASE("Every embedded scene file loads without any diagnostic", "[scene][assets]") {
    REQUIRE(embedded_scene_files().size() >= 11);
    std::set<std::string> names;
    for (const EmbeddedSceneFile& f : embedded_scene_files()) {
        std::string name(f.name);
        INFO(name);
        CHECK(names.insert(name).second);
        LoadResult r = load_native_scene_text(std::string(f.text), "builtin:" + name, "");
        INFO(all_messages(r.diagnostics));
        REQUIRE(r.scene);
        CHECK(r.diagnostics.all().empty());
        CHECK(r.scene->name == name);  // the file's "name" is its file name
        CHECK_FALSE(r.scene->cameras.empty());
        for (size_t i = 0; i < r.scene->meshes.size(); ++i)  // self-contained: no model files
            CHECK(r.scene->meshes[i].source.file.empty());
    }
}

TEST_CASE("The registry lists each built-in once, in a fixed order, and each resolves", "[scene][assets]") {
    // The order `ptcr scenes` prints (and scripts/same-images.sh renders).
    const std::vector<std::string> expected = {
        "cornell",       "furnace",      "furnace-half",      "materials",  "fog-shafts",
        "murky-glass",   "seed-outdoor", "seed-sun-slit",     "seed-sphere-chart",
        "seed-water",    "seed-cornell-spheres", "seed-nested", "seed-glow-fog", "seed-rgb-shafts"};
    std::vector<std::string> names;
    std::set<std::string> unique;
    for (const BuiltinSceneInfo& b : builtin_scenes()) {
        names.push_back(b.name);
        CHECK(unique.insert(b.name).second);
        CHECK_FALSE(b.description.empty());
    }
    CHECK(names == expected);
    for (const std::string& name : names) {
        if (name == "seed-outdoor" || name == "seed-glow-fog") continue;  // large meshes: test_scene.cpp bakes them
        INFO(name);
        LoadResult r = load_builtin_scene(name);
        INFO(all_messages(r.diagnostics));
        REQUIRE(r.scene);
        CHECK(r.diagnostics.all().empty());
        CHECK(r.scene->name == name);
    }
}

TEST_CASE("Built-in scene errors name builtin:NAME", "[scene][assets]") {
    LoadResult unknown = load_builtin_scene("nope");
    REQUIRE_FALSE(unknown.scene);
    REQUIRE(unknown.diagnostics.all().size() == 1);
    CHECK(unknown.diagnostics.all()[0].loc.file == "builtin:nope");
    CHECK(unknown.diagnostics.all()[0].message.find("known: cornell, furnace,") != std::string::npos);
    // An embedded file is read as the file "builtin:NAME": a broken one would say so, with the line.
    LoadResult broken = load_native_scene_text("{\n  \"ptcr\": 1,\n  \"objects\": 3\n}\n", "builtin:broken", "");
    REQUIRE_FALSE(broken.scene);
    REQUIRE_FALSE(broken.diagnostics.all().empty());
    CHECK(format_diagnostic(broken.diagnostics.all()[0]).rfind("error: builtin:broken:3: ", 0) == 0);
}

TEST_CASE("The furnace shorthand is the furnace scene with the asked albedo", "[scene][assets]") {
    SceneDesc half = make_furnace_scene(0.5f), builtin = *make_builtin_scene("furnace-half");
    CHECK(half.name == builtin.name);
    REQUIRE(half.materials.size() == builtin.materials.size());
    CHECK(half.materials[0].base_color == builtin.materials[0].base_color);
    CHECK(make_furnace_scene(1.0f).name == "furnace");
    CHECK(make_furnace_scene(1.0f).materials[0].base_color == Vec3(1.0f));
}
