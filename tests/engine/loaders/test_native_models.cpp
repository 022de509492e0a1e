// Native scene format: meshes that reference model files (OBJ, glTF), merged on load and
// saved back as references.
#include <catch2/catch.hpp>
#include <string>

#include "engine/loaders/native_scene.h"
#include "engine/scene_loader.h"
#include "native_test_util.h"

using namespace ptcr;
using namespace ptcr::native_test;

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
