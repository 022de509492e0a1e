#pragma once
// Helpers shared by the editor tests: temporary scene files and a small scene to import.
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

#include "engine/scene_desc.h"

namespace ptcr::test {

namespace fs = std::filesystem;

inline fs::path temp_file(const std::string& stem) {
    static std::atomic<int> counter{0};
    fs::path dir = fs::temp_directory_path() / ("ptcr_editor_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir / (stem + "_" + std::to_string(counter++) + ".ptcr.json");
}

/// A small scene to import: two meshes, two materials (one textured), an image, a light and a
/// camera, with indices that differ from the host scene's.
inline SceneDesc make_import_scene() {
    SceneDesc s;
    s.name = "imported";
    MeshDesc tri;
    tri.name = "tri";
    tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    tri.indices = {0, 1, 2};
    MeshDesc quad = tri;
    quad.name = "quad";
    quad.positions.push_back({1, 1, 0});
    quad.indices.insert(quad.indices.end(), {1, 3, 2});
    s.add_mesh(tri);
    s.add_mesh(quad);
    Image img;
    img.name = "imported checker";
    img.width = img.height = 2;
    img.channels = 3;
    img.u8 = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
    s.add_image(img);
    TextureDesc t;
    t.name = "imported tex";
    t.image = 0;
    s.add_texture(t);
    MaterialDesc plain = diffuse_material("imported plain", Vec3(0.1f, 0.2f, 0.3f));
    MaterialDesc textured = diffuse_material("imported textured", Vec3(1.0f));
    textured.base_color_texture.texture = 0;
    textured.sheen_color_texture.texture = 0;
    s.add_material(plain);
    s.add_material(textured);
    ObjectDesc a;
    a.name = "imp A";
    a.mesh = 1;
    a.material = 1;
    ObjectDesc b;
    b.name = "imp B";
    b.mesh = 0;
    b.material = 0;
    ObjectDesc c;
    c.name = "imp C (default material)";
    c.mesh = 0;
    c.material = -1;
    s.add_object(a);
    s.add_object(b);
    s.add_object(c);
    LightDesc l;
    l.name = "imported light";
    s.lights.push_back(l);
    CameraDesc cam;
    cam.name = "imported cam";
    s.add_camera(cam);
    return s;
}

}  // namespace ptcr::test
