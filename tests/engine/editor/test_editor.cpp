// Tests for the editing model's history (engine/editor/document.h): exact undo/redo round trips
// (whole-scene fingerprints), nesting, live drags, transform merging, bounds, delete/duplicate/
// selection, snapshots that never copy meshes, and randomized sequences against a model.
#include <catch2/catch.hpp>
#include <random>
#include <string>
#include <vector>

#include "engine/builtin_scenes.h"
#include "engine/editor/document.h"
#include "test_editor_fingerprint.h"
#include "test_editor_util.h"

using namespace ptcr;
using test::make_import_scene;

namespace {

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
