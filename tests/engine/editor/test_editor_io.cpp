// Tests for the editing model's import and save (engine/editor/document.h): index remapping,
// dirty tracking, save -> load round trips through engine/loaders/native_scene.h, and saving
// without the meshes kept only for undo.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/builtin_scenes.h"
#include "engine/editor/document.h"
#include "engine/material_slots.h"
#include "engine/loaders/native_scene.h"
#include "test_editor_fingerprint.h"
#include "test_editor_util.h"

using namespace ptcr;
using test::make_import_scene;
using test::temp_file;
namespace fs = std::filesystem;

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

TEST_CASE("editor: save then load round-trips sky, sun, fog, interior media and sampler", "[editor]") {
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

