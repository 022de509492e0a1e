// The viewer's file browser listing and screenshot names (no display needed).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>

#include <unistd.h>

#include "ui/file_dialog.h"
#include "ui/screenshot.h"

using namespace ptcr::ui;
namespace fs = std::filesystem;

TEST_CASE("File browser lists directories first, filters by extension, hides dot files", "[viewer]") {
    fs::path dir = fs::temp_directory_path() / ("ptcr-filedialog-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "models");
    for (const char* f : {"b.GLB", "a.obj", "notes.txt", ".hidden.json", "scene.json"}) std::ofstream(dir / f) << "x";
    fs::create_directories(dir / ".git");
    std::string error;
    auto all = list_directory(dir.string(), {}, &error);
    CHECK(error.empty());
    REQUIRE(all.size() == 5);  // models/, a.obj, b.GLB, notes.txt, scene.json
    CHECK(all[0].is_dir);
    CHECK(all[0].name == "models");
    auto scenes = list_directory(dir.string(), {".glb", ".obj", ".json"}, &error);
    REQUIRE(scenes.size() == 4);
    CHECK(scenes[1].name == "a.obj");
    CHECK(scenes[2].name == "b.GLB");  // extensions match case-insensitively
    CHECK(scenes[3].name == "scene.json");
    auto missing = list_directory((dir / "nope").string(), {}, &error);
    CHECK(missing.empty());
    CHECK_FALSE(error.empty());
    fs::remove_all(dir);
}

TEST_CASE("Screenshot names carry the date, time and spp", "[viewer]") {
    const std::string name = screenshot_basename(256);
    CHECK(std::regex_match(name, std::regex(R"(ptcr-\d{8}-\d{6}-256spp)")));
}

TEST_CASE("Save never overwrites a glTF or OBJ with native JSON; Save As proposes a .json", "[viewer]") {
    CHECK(saves_in_place("/tmp/scene.json"));
    CHECK(saves_in_place("Scene.JSON"));
    for (const char* p : {"", "/m/Duck.glb", "/m/Box.gltf", "bunny.obj", "old.scn", "noext"}) CHECK_FALSE(saves_in_place(p));
    CHECK(save_as_default("") == "scene.json");
    CHECK(save_as_default("/m/glTF/Duck.gltf") == "/m/glTF/Duck.json");
    CHECK(save_as_default("/m/Duck.glb") == "/m/Duck.json");
    CHECK(save_as_default("/s/a.json") == "/s/a.json");
    for (const char* p : {"/m/Duck.glb", "x.obj", "y.scn"}) CHECK(saves_in_place(save_as_default(p)));
}
