// Tests for the editing model (engine/editor/document.h): exact undo/redo round trips (states
// compared as their saved native JSON), history merging and bounds, import remapping,
// delete/duplicate/selection, snapshots that never copy meshes, dirty tracking and save/load.
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/builtin_scenes.h"
#include "engine/editor/document.h"
#include "engine/editor/material_slots.h"
#include "engine/loaders/native_scene.h"
#include "test_editor_fingerprint.h"

using namespace ptcr;
namespace fs = std::filesystem;

namespace {

fs::path temp_file(const std::string& stem) {
    static std::atomic<int> counter{0};
    fs::path dir = fs::temp_directory_path() / ("ptcr_editor_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir / (stem + "_" + std::to_string(counter++) + ".ptcr.json");
}

/// A small scene to import: two meshes, two materials (one textured), an image, a light and a
/// camera, with indices that differ from the host scene's.
SceneDesc make_import_scene() {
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

template <class T>
concept HasMeshStorage = requires(T t) { t.meshes; };
template <class T>
concept HasImageStorage = requires(T t) { t.images; };

}  // namespace

TEST_CASE("editor: ChangeKind flags combine and test", "[editor]") {
    ChangeKind k = ChangeKind::Materials | ChangeKind::Lighting;
    CHECK(has_any(k, ChangeKind::Materials));
    CHECK(has_any(k, ChangeKind::Lighting));
    CHECK_FALSE(has_any(k, ChangeKind::Camera));
    CHECK_FALSE(needs_restart(ChangeKind::Display));
    CHECK_FALSE(needs_restart(ChangeKind::Metadata));
    CHECK(needs_restart(ChangeKind::Display | ChangeKind::Camera));
    CHECK((~ChangeKind::Display & ChangeKind::Display) == ChangeKind::None);
}

TEST_CASE("editor: undo and redo restore every state exactly", "[editor]") {
    Document doc(make_cornell_box());
    REQUIRE(doc.scene().objects.size() >= 3);
    std::vector<std::string> states{test::fingerprint(doc.scene())};
    std::vector<uint64_t> versions{doc.version()};
    auto record = [&] {
        INFO("step " << states.size());
        CHECK(doc.version() > versions.back());
        versions.push_back(doc.version());
        states.push_back(test::fingerprint(doc.scene()));
        CHECK(states.back() != states[states.size() - 2]);  // every step changed something
    };

    doc.begin_edit("Roughness");
    doc.scene_for_edit().materials[0].roughness = 0.25f;
    doc.scene_for_edit().materials[0].sheen_color = Vec3(0.5f);
    doc.end_edit(ChangeKind::Materials);
    record();
    doc.set_object_transform(1, compose_trs({0.1, 0.2, 0.3}, {10, 20, 30}, {1, 2, 3}), false);
    record();
    doc.begin_edit("Sky");
    doc.scene_for_edit().background.kind = BackgroundDesc::Kind::Sky;
    doc.scene_for_edit().sun.enabled = true;
    doc.scene_for_edit().fog.enabled = true;
    doc.scene_for_edit().fog.medium.sigma_s = Vec3(0.01f);
    doc.end_edit(ChangeKind::Lighting);
    record();
    doc.delete_object(0);
    record();
    doc.add_object(ObjectDesc{"ball", ShapeKind::Sphere, -1, -1, Mat4d(1.0), true},
                   diffuse_material("ball paint", Vec3(0.9f, 0.1f, 0.1f)));
    record();
    doc.import_scene(make_import_scene());
    record();
    doc.duplicate_object(2);
    record();

    const size_t steps = states.size() - 1;
    REQUIRE(doc.undo_steps() == steps);
    for (size_t i = steps; i-- > 0;) {
        REQUIRE(doc.undo());
        CHECK(doc.version() > versions.back());
        versions.push_back(doc.version());
        CHECK(test::fingerprint(doc.scene()) == states[i]);
    }
    CHECK_FALSE(doc.undo());
    CHECK_FALSE(doc.dirty());
    for (size_t i = 1; i <= steps; ++i) {
        REQUIRE(doc.redo());
        CHECK(test::fingerprint(doc.scene()) == states[i]);
    }
    CHECK_FALSE(doc.redo());
    CHECK(doc.dirty());
}

TEST_CASE("editor: labels, nesting, empty and cancelled edits", "[editor]") {
    Document doc(make_cornell_box());
    const std::string before = test::fingerprint(doc.scene());
    doc.begin_edit("Nothing");
    doc.end_edit(ChangeKind::None);
    CHECK_FALSE(doc.can_undo());  // a click without a change is no undo step

    doc.begin_edit("Outer");
    doc.scene_for_edit().materials[0].metallic = 1.0f;
    doc.begin_edit("Inner");
    doc.scene_for_edit().materials[0].roughness = 0.1f;
    doc.end_edit(ChangeKind::Materials);
    CHECK(doc.edit_open());
    CHECK_FALSE(doc.can_undo());  // no undo while a step is open
    doc.end_edit(ChangeKind::Materials);
    CHECK(doc.undo_steps() == 1);
    CHECK(doc.undo_label() == "Outer");
    REQUIRE(doc.undo());
    CHECK(doc.redo_label() == "Outer");
    CHECK(test::fingerprint(doc.scene()) == before);

    doc.set_edit_tag(7);  // no open step: ignored
    CHECK(doc.edit_tag() == 0);
    doc.begin_edit("Tagged");
    doc.set_edit_tag(7);
    CHECK(doc.edit_tag() == 7);
    doc.end_edit(ChangeKind::None);
    CHECK(doc.edit_tag() == 0);

    doc.begin_edit("Cancelled");
    doc.scene_for_edit().lights.push_back(LightDesc{});
    doc.update_edit(ChangeKind::Lighting);
    doc.cancel_edit();
    CHECK(test::fingerprint(doc.scene()) == before);
    CHECK(doc.undo_steps() == 0);
    CHECK(doc.can_redo());  // a cancelled step does not clear the redo stack
}

TEST_CASE("editor: a live drag bumps the version every frame and is one undo step", "[editor]") {
    Document doc(make_cornell_box());
    const float r0 = doc.scene().materials[0].roughness;
    doc.take_changes();
    doc.begin_edit("Roughness");
    uint64_t v = doc.version();
    for (int frame = 1; frame <= 10; ++frame) {
        doc.scene_for_edit().materials[0].roughness = 0.1f * static_cast<float>(frame);
        doc.update_edit(ChangeKind::Materials);
        CHECK(doc.version() > v);  // the renderer sees every frame of the drag
        v = doc.version();
        CHECK(doc.last_change() == ChangeKind::Materials);
        CHECK(doc.take_changes() == ChangeKind::Materials);
        CHECK(doc.take_changes() == ChangeKind::None);
    }
    doc.end_edit(ChangeKind::Materials);
    CHECK(doc.version() == v);  // already announced: no extra restart at the end
    CHECK(doc.undo_steps() == 1);
    REQUIRE(doc.undo());
    CHECK(doc.scene().materials[0].roughness == r0);
    CHECK(doc.take_changes() == ChangeKind::Materials);
}

TEST_CASE("editor: consecutive transform drags merge into one undo step", "[editor]") {
    Document doc(make_cornell_box());
    const Mat4d m0 = doc.scene().objects[1].transform;
    for (int i = 1; i <= 20; ++i)
        doc.set_object_transform(1, translation_matrix({0.01 * i, 0, 0}) * m0, i > 1);
    CHECK(doc.undo_steps() == 1);
    CHECK(doc.scene().objects[1].transform == translation_matrix({0.2, 0, 0}) * m0);

    // A new drag (merge false), a different object, or any other edit in between: new steps.
    doc.set_object_transform(1, m0, false);
    CHECK(doc.undo_steps() == 2);
    doc.set_object_transform(2, m0, true);
    CHECK(doc.undo_steps() == 3);
    doc.begin_edit("Paint");
    doc.scene_for_edit().materials[0].base_color = Vec3(0.5f);
    doc.end_edit(ChangeKind::Materials);
    doc.set_object_transform(2, translation_matrix({1, 0, 0}), true);
    CHECK(doc.undo_steps() == 5);

    // After an undo, a "merging" drag must not modify the undone step.
    REQUIRE(doc.undo());
    doc.set_object_transform(2, translation_matrix({2, 0, 0}), true);
    CHECK(doc.undo_steps() == 5);
    REQUIRE(doc.undo());
    REQUIRE(doc.undo());  // the paint
    REQUIRE(doc.undo());  // object 2's first move
    REQUIRE(doc.undo());  // object 1 back to the merged drag's end
    CHECK(doc.scene().objects[1].transform == translation_matrix({0.2, 0, 0}) * m0);
    REQUIRE(doc.undo());  // the whole merged drag
    CHECK(doc.scene().objects[1].transform == m0);
    CHECK_FALSE(doc.can_undo());
}

TEST_CASE("editor: history is bounded", "[editor]") {
    Document doc(make_cornell_box());
    for (size_t i = 0; i < Document::kMaxUndoSteps + 50; ++i) {
        doc.begin_edit("step");
        doc.scene_for_edit().settings.spp = static_cast<int>(i + 1);
        doc.end_edit(ChangeKind::Settings);
    }
    CHECK(doc.undo_steps() == Document::kMaxUndoSteps);
    while (doc.undo()) {
    }
    CHECK(doc.scene().settings.spp == 50);  // the oldest 50 steps were dropped
    CHECK(doc.history_bytes() <= Document::kMaxHistoryBytes);
}

TEST_CASE("editor: import remaps every index", "[editor]") {
    Document doc(make_cornell_box());
    const SceneDesc host = doc.scene();
    const SceneDesc other = make_import_scene();
    std::vector<int> ids = doc.import_scene(other);
    const SceneDesc& s = doc.scene();
    REQUIRE(ids.size() == other.objects.size());
    CHECK(s.objects.size() == host.objects.size() + other.objects.size());
    CHECK(s.meshes.size() == host.meshes.size() + other.meshes.size());
    CHECK(s.materials.size() == host.materials.size() + other.materials.size());
    CHECK(s.images.size() == host.images.size() + other.images.size());
    CHECK(s.textures.size() == host.textures.size() + other.textures.size());
    CHECK(s.cameras.size() == host.cameras.size() + other.cameras.size());
    CHECK(s.lights.size() == host.lights.size() + other.lights.size());
    CHECK(has_any(doc.last_change(), ChangeKind::Geometry));

    // Host objects are untouched; each imported object uses the mesh and material it had.
    for (size_t i = 0; i < host.objects.size(); ++i) {
        CHECK(s.objects[i].mesh == host.objects[i].mesh);
        CHECK(s.objects[i].material == host.objects[i].material);
    }
    for (size_t k = 0; k < ids.size(); ++k) {
        const ObjectDesc& o = s.objects[static_cast<size_t>(ids[k])];
        const ObjectDesc& src = other.objects[k];
        INFO(src.name);
        CHECK(o.name == src.name);
        REQUIRE(o.mesh >= 0);
        REQUIRE(o.mesh < static_cast<int>(s.meshes.size()));
        CHECK(s.meshes[static_cast<size_t>(o.mesh)].name == other.meshes[static_cast<size_t>(src.mesh)].name);
        if (src.material < 0) {
            CHECK(o.material == -1);
        } else {
            REQUIRE(o.material < static_cast<int>(s.materials.size()));
            CHECK(s.materials[static_cast<size_t>(o.material)].name ==
                  other.materials[static_cast<size_t>(src.material)].name);
        }
    }
    // Texture slots and texture images point at the imported texture and image.
    for (const MaterialDesc& m : s.materials)
        for_each_texture_slot(m, [&](const TextureSlotInfo& info, const TextureSlot& slot) {
            INFO(m.name << " " << info.label);
            CHECK(slot.texture < static_cast<int>(s.textures.size()));
            if (slot.present()) CHECK(s.textures[static_cast<size_t>(slot.texture)].name == "imported tex");
        });
    const MaterialDesc& tm = s.materials[host.materials.size() + 1];
    CHECK(tm.base_color_texture.present());
    CHECK(tm.sheen_color_texture.present());
    const TextureDesc& t = s.textures.back();
    REQUIRE(t.image >= 0);
    CHECK(s.images[static_cast<size_t>(t.image)].name == "imported checker");

    // Broken indices in the imported scene become "none", never an index into the host's data.
    SceneDesc broken = make_import_scene();
    broken.objects[0].mesh = 99;
    broken.objects[1].material = 42;
    broken.materials[1].normal_texture.texture = 5;
    broken.textures[0].image = 3;
    Document doc2(make_cornell_box());
    std::vector<int> ids2 = doc2.import_scene(broken);
    CHECK(doc2.scene().objects[static_cast<size_t>(ids2[0])].mesh == -1);
    CHECK(doc2.scene().objects[static_cast<size_t>(ids2[1])].material == -1);
    CHECK(doc2.scene().materials.back().normal_texture.texture == -1);
    CHECK(doc2.scene().textures.back().image == -1);

    // Undo detaches the appended meshes; redo gives the same buffers back (moved, not copied).
    const Vec3* quad_data = s.meshes.back().positions.data();
    REQUIRE(doc.undo());
    CHECK(doc.scene().meshes.size() == host.meshes.size());
    CHECK(doc.scene().images.size() == host.images.size());
    REQUIRE(doc.redo());
    CHECK(doc.scene().meshes.back().positions.data() == quad_data);
    CHECK(doc.scene().images.back().name == "imported checker");
}

TEST_CASE("editor: delete, duplicate and selection", "[editor]") {
    Document doc(make_cornell_box());
    const size_t n = doc.scene().objects.size();
    REQUIRE(n >= 4);
    const std::string name2 = doc.scene().objects[2].name;
    doc.select(2);
    CHECK(doc.selected() == 2);
    doc.delete_object(0);  // selection follows its object
    CHECK(doc.selected() == 1);
    CHECK(doc.scene().objects[1].name == name2);
    doc.delete_object(1);  // deleting the selected object clears the selection
    CHECK(doc.selected() == -1);
    CHECK(doc.scene().objects.size() == n - 2);
    CHECK(doc.scene().meshes.size() == make_cornell_box().meshes.size());  // meshes stay
    REQUIRE(doc.undo());
    CHECK(doc.selected() == 1);  // undo restores the selection with the object
    CHECK(doc.scene().objects[1].name == name2);

    int d = doc.duplicate_object(1);
    CHECK(d == static_cast<int>(n - 1));
    CHECK(doc.selected() == d);
    const ObjectDesc& copy = doc.scene().objects[static_cast<size_t>(d)];
    CHECK(copy.name == name2 + " copy");
    CHECK(copy.mesh == doc.scene().objects[1].mesh);
    CHECK(copy.material == doc.scene().objects[1].material);
    CHECK(copy.transform == doc.scene().objects[1].transform);
    CHECK(doc.duplicate_object(99) == -1);
    doc.delete_object(-1);  // out of range: ignored, no step
    CHECK(doc.undo_label() == "Duplicate " + name2);
    doc.select(1000);
    CHECK(doc.selected() == -1);

    int a = doc.add_object(ObjectDesc{"new ball", ShapeKind::Sphere, -1, -1, Mat4d(1.0), true},
                           diffuse_material("new paint", Vec3(0.2f)));
    const ObjectDesc& added = doc.scene().objects[static_cast<size_t>(a)];
    REQUIRE(added.material >= 0);
    CHECK(doc.scene().materials[static_cast<size_t>(added.material)].name == "new paint");
    CHECK(doc.selected() == a);
}

TEST_CASE("editor: undo snapshots never hold mesh or image data", "[editor]") {
    static_assert(HasMeshStorage<SceneDesc> && HasImageStorage<SceneDesc>);  // the probes work
    static_assert(!HasMeshStorage<SceneSnapshot> && !HasImageStorage<SceneSnapshot>);

    SceneDesc scene = make_cornell_box();
    MeshDesc big;
    big.name = "big";
    const size_t nv = 1000000;
    big.positions.resize(nv, Vec3(0.0f));
    big.normals.resize(nv, Vec3(0, 1, 0));
    big.indices.resize(3 * (nv - 2));
    for (size_t i = 0; i < big.indices.size(); ++i) big.indices[i] = static_cast<uint32_t>(i / 3 + i % 3);
    ObjectDesc o;
    o.name = "big object";
    o.mesh = scene.add_mesh(std::move(big));
    scene.add_object(o);
    const size_t mesh_bytes = nv * 2 * sizeof(Vec3) + 3 * (nv - 2) * sizeof(uint32_t);

    Document doc(std::move(scene));
    const int obj = static_cast<int>(doc.scene().objects.size()) - 1;
    const Vec3* data = doc.scene().meshes.back().positions.data();
    for (int i = 0; i < 100; ++i) {
        if (i % 2) {
            doc.set_object_transform(obj, translation_matrix({0.01 * i, 0, 0}), false);
        } else {
            doc.begin_edit("colour");
            doc.scene_for_edit().materials[0].base_color = Vec3(0.01f * static_cast<float>(i));
            doc.end_edit(ChangeKind::Materials);
        }
    }
    CHECK(doc.undo_steps() == 100);
    // 100 steps cost less than a tenth of one copy of the mesh (copying would cost 100 copies).
    CHECK(doc.history_bytes() < mesh_bytes / 10);
    while (doc.undo()) {
    }
    while (doc.redo()) {
    }
    CHECK(doc.scene().meshes.back().positions.data() == data);  // the same buffer throughout
    CHECK(doc.scene().meshes.back().positions.size() == nv);
}

TEST_CASE("editor: dirty follows the saved state; save then load round-trips edits", "[editor]") {
    Document doc(make_cornell_box());
    CHECK_FALSE(doc.dirty());
    doc.set_object_transform(0, translation_matrix({1, 2, 3}), false);
    CHECK(doc.dirty());
    REQUIRE(doc.undo());
    CHECK_FALSE(doc.dirty());
    REQUIRE(doc.redo());
    CHECK(doc.dirty());

    // Non-default values in every group the panels edit that the native format stores.
    doc.begin_edit("everything");
    SceneDesc& s = doc.scene_for_edit();
    MaterialDesc& m = s.materials[0];
    m.metallic = 0.5f; m.roughness = 0.25f; m.emission = Vec3(1, 2, 3); m.alpha = 0.5f;
    m.alpha_mode = AlphaMode::Mask; m.alpha_cutoff = 0.3f; m.specular = 0.7f; m.specular_color = Vec3(0.9f, 0.8f, 0.7f);
    m.transmission = 0.6f; m.thickness = 0.1f; m.attenuation_distance = 2.0f; m.attenuation_color = Vec3(0.5f);
    m.clearcoat = 0.8f; m.clearcoat_roughness = 0.2f; m.sheen_color = Vec3(0.3f); m.sheen_roughness = 0.6f;
    m.unlit = true; m.edge_tint = Vec3(0.9f, 0.5f, 0.2f); m.cosine_emission = true; m.two_sided_emission = true;
    m.double_sided = true; m.ior = 1.33f;
    m.normal_texture.texcoord = 1;
    m.normal_texture.scale = 0.5f;
    m.normal_texture.transform.rotation = 0.25f;
    LightDesc spot;
    spot.name = "spot";
    spot.kind = LightDesc::Kind::Spot;
    spot.inner_cone = 0.2f;
    spot.outer_cone = 0.5f;
    spot.intensity = 40.0f;
    spot.color = Vec3(1.0f, 0.5f, 0.25f);
    spot.transform = compose_trs({1, 2, 3}, {-30, 10, 0}, {1, 1, 1});
    s.lights.push_back(spot);
    s.background.color = Vec3(0.1f, 0.2f, 0.3f);
    s.objects[1].visible = false;
    s.objects[1].name = "renamed";
    s.objects[2].transform = compose_trs({0.5, 0, 0}, {0, 33, 0}, {2, 1, 1});
    s.settings.spp = 7;
    s.settings.max_bounces = 3;
    doc.end_edit(ChangeKind::All);

    fs::path p = temp_file("saved");
    Diagnostics diag;
    REQUIRE(doc.save(p.string(), diag));
    CHECK_FALSE(diag.has_errors());
    CHECK_FALSE(doc.dirty());
    CHECK(doc.path() == p.string());
    LoadResult back = load_native_scene(p.string());
    REQUIRE(back.scene);
    CHECK(test::fingerprint(*back.scene) == test::fingerprint(doc.scene()));
    fs::remove(p);

    doc.set_object_transform(0, translation_matrix({3, 2, 1}), true);
    CHECK(doc.dirty());  // even a merged drag after saving makes the document dirty

    Diagnostics bad;
    CHECK_FALSE(doc.save("/nonexistent-dir/x.ptcr.json", bad));
    CHECK(bad.has_errors());
    CHECK(doc.path() == p.string());
}

TEST_CASE("editor: save leaves out the meshes of deleted objects", "[editor]") {
    Document doc(make_cornell_box());
    const SceneDesc& s = doc.scene();
    // Find an object whose mesh nobody else uses, and remember the others' mesh names.
    int victim = -1;
    for (size_t i = 0; i < s.objects.size() && victim < 0; ++i) {
        int users = 0;
        for (const ObjectDesc& o : s.objects) users += o.mesh == s.objects[i].mesh;
        if (s.objects[i].mesh >= 0 && users == 1) victim = static_cast<int>(i);
    }
    REQUIRE(victim >= 0);
    const std::string victim_mesh = s.meshes[static_cast<size_t>(s.objects[static_cast<size_t>(victim)].mesh)].name;
    doc.delete_object(victim);
    std::vector<std::string> mesh_of_object;
    for (const ObjectDesc& o : s.objects) mesh_of_object.push_back(o.mesh >= 0 ? s.meshes[static_cast<size_t>(o.mesh)].name : "");
    const size_t meshes_in_memory = s.meshes.size();
    const Vec3* first_data = s.meshes.front().positions.data();

    fs::path p = temp_file("compacted");
    Diagnostics diag;
    REQUIRE(doc.save(p.string(), diag));
    LoadResult back = load_native_scene(p.string());
    REQUIRE(back.scene);
    CHECK(back.scene->meshes.size() == meshes_in_memory - 1);
    for (const MeshDesc& m : back.scene->meshes) CHECK(m.name != victim_mesh);
    REQUIRE(back.scene->objects.size() == mesh_of_object.size());
    for (size_t i = 0; i < mesh_of_object.size(); ++i) {
        const ObjectDesc& o = back.scene->objects[i];
        CHECK((o.mesh >= 0 ? back.scene->meshes[static_cast<size_t>(o.mesh)].name : "") == mesh_of_object[i]);
    }
    // The document keeps every mesh, in place, and the deletion can still be undone.
    CHECK(doc.scene().meshes.size() == meshes_in_memory);
    CHECK(doc.scene().meshes.front().positions.data() == first_data);
    REQUIRE(doc.undo());
    CHECK(doc.scene().objects[static_cast<size_t>(victim)].mesh >= 0);
    fs::remove(p);
}

// The environment and interior-medium fields are new in the scene contract; the native format
// learns them on the lights/media branches. Expected to pass once those are merged (then drop
// the [!mayfail] tag).
TEST_CASE("editor: save then load round-trips sky, sun, fog, interior media and sampler", "[editor][!mayfail]") {
    Document doc(make_cornell_box());
    doc.begin_edit("environment");
    SceneDesc& s = doc.scene_for_edit();
    s.materials[0].interior_scattering = Vec3(0.1f, 0.2f, 0.3f);
    s.materials[0].interior_g = 0.4f;
    s.background.kind = BackgroundDesc::Kind::Sky;
    s.background.turbidity = 5.0f;
    s.background.ground_albedo = Vec3(0.2f);
    s.background.rotation_deg = 30.0f;
    s.background.intensity = 2.0f;
    s.sun.enabled = true; s.sun.elevation_deg = 20.0f; s.sun.azimuth_deg = 100.0f; s.sun.from_sky = false;
    s.sun.angular_diameter_deg = 1.0f; s.sun.irradiance = 5.0f; s.sun.color = Vec3(1.0f, 0.9f, 0.8f);
    s.fog.enabled = true; s.fog.medium.sigma_a = Vec3(0.01f); s.fog.medium.sigma_s = Vec3(0.02f); s.fog.medium.g = 0.5f;
    s.settings.sampler = SamplerKind::Sobol;
    doc.end_edit(ChangeKind::All);
    fs::path p = temp_file("environment");
    Diagnostics diag;
    REQUIRE(doc.save(p.string(), diag));
    LoadResult back = load_native_scene(p.string());
    REQUIRE(back.scene);
    CHECK(test::fingerprint(*back.scene) == test::fingerprint(doc.scene()));
    fs::remove(p);
}

TEST_CASE("editor: random edit, undo and redo sequences stay consistent", "[editor]") {
    // A model of the history: the fingerprints of the states behind and ahead of the current
    // one. Every operation that adds an undo step pushes the previous state; undo and redo must
    // reproduce the recorded states exactly, and every index must stay valid throughout.
    for (uint32_t seed : {1u, 2u, 3u}) {
        INFO("seed " << seed);
        std::mt19937 rng(seed);
        auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<uint32_t>(n)); };
        Document doc(make_cornell_box());
        std::vector<std::string> past, future;
        std::string now = test::fingerprint(doc.scene());
        for (int step = 0; step < 150; ++step) {
            const int n_obj = static_cast<int>(doc.scene().objects.size());
            const size_t steps_before = doc.undo_steps();
            const int op = pick(9);
            if (op == 0 && doc.can_undo()) {
                REQUIRE(doc.undo());
                future.push_back(now);
                now = past.back();
                past.pop_back();
                REQUIRE(test::fingerprint(doc.scene()) == now);
                continue;
            }
            if (op == 1 && doc.can_redo()) {
                REQUIRE(doc.redo());
                past.push_back(now);
                now = future.back();
                future.pop_back();
                REQUIRE(test::fingerprint(doc.scene()) == now);
                continue;
            }
            if (op == 2 && n_obj > 0) doc.delete_object(pick(n_obj));
            else if (op == 3 && n_obj > 0) doc.duplicate_object(pick(n_obj));
            else if (op == 4 && n_obj > 0)
                doc.set_object_transform(pick(2), translation_matrix({0.1 * pick(10), 0.0, 0.0}), pick(2) == 1);
            else if (op == 5) doc.import_scene(make_import_scene());
            else if (op == 6) {
                doc.begin_edit("paint");
                if (!doc.scene().materials.empty())
                    doc.scene_for_edit().materials[static_cast<size_t>(pick(static_cast<int>(doc.scene().materials.size())))]
                        .roughness = 0.1f * static_cast<float>(pick(10));
                doc.update_edit(ChangeKind::Materials);
                if (pick(4) == 0) doc.cancel_edit();
                else doc.end_edit(ChangeKind::Materials);
            } else if (op == 7) {
                doc.add_object(ObjectDesc{"ball", ShapeKind::Sphere, -1, -1, Mat4d(1.0), true},
                               diffuse_material("ball paint", Vec3(0.5f)));
            } else if (op == 8) {
                doc.select(pick(n_obj + 1) - 1);
            }
            const std::string after = test::fingerprint(doc.scene());
            if (doc.undo_steps() > steps_before) {
                past.push_back(now);
                future.clear();
            } else if (after != now) {
                // Merged into the newest step (a transform drag): the state behind is the same.
                REQUIRE(op == 4);
                future.clear();
            }
            now = after;
            // Invariants: every index refers to existing data; meshes are append-only.
            const SceneDesc& s = doc.scene();
            for (const ObjectDesc& o : s.objects) {
                CHECK(o.mesh < static_cast<int>(s.meshes.size()));
                CHECK(o.material < static_cast<int>(s.materials.size()));
            }
            for (const TextureDesc& t : s.textures) CHECK(t.image < static_cast<int>(s.images.size()));
            CHECK(doc.selected() < static_cast<int>(s.objects.size()));
            CHECK_FALSE(doc.edit_open());
        }
        // Everything can be undone back to the start.
        while (doc.undo()) {
            REQUIRE_FALSE(past.empty());
            now = past.back();
            past.pop_back();
            REQUIRE(test::fingerprint(doc.scene()) == now);
        }
        CHECK(past.empty());
        CHECK_FALSE(doc.dirty());
    }
}
