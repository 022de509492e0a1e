// The scene panels on a headless Dear ImGui context (no window, no GL): drawing them never
// modifies the document, and real mouse interactions with the bound widgets give one undo step
// per drag or click while the renderer sees every frame of a drag.
#include <imgui.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>

#include "engine/builtin_scenes.h"
#include "engine/editor/document.h"
#include "engine/material_slots.h"
#include "ui/panels/edit_widgets.h"
#include "ui/panels/scene_panels.h"
#include "tests/ui/headless_imgui.h"

using namespace ptcr;
using namespace ptcr::ui;
using ptcr::ui::test::HeadlessImGui;

namespace {

/// Opens every collapsing header and tree node of the panels (their open state lives in the
/// windows' ImGui storage, keyed like the panels key them), so that drawing reaches every widget.
void open_everything(const Document& doc) {
    ImGuiStorage* st = nullptr;
    ImGui::Begin("Outline");
    st = ImGui::GetStateStorage();
    for (const char* id : {"###objects", "###lights", "###cameras", "Environment"}) st->SetInt(ImGui::GetID(id), 1);
    ImGui::End();
    const int sel = doc.selected();
    if (sel < 0) return;
    const int mat = doc.scene().objects[static_cast<size_t>(sel)].material;
    ImGui::Begin("Material");
    st = ImGui::GetStateStorage();
    ImGui::PushID(mat);
    for (const char* title : {"Base", "Metal / roughness", "Emission", "Alpha", "Specular", "Transmission / volume",
                              "Interior medium", "Clearcoat", "Sheen"}) {
        st->SetInt(ImGui::GetID(title), 1);
        ImGui::PushID(title);
        for (const TextureSlotInfo& info : kTextureSlots) {
            ImGui::PushID(info.label);
            st->SetInt(ImGui::GetID((std::string("###") + info.label).c_str()), 1);
            ImGui::PopID();
        }
        ImGui::PopID();
    }
    ImGui::PopID();
    ImGui::End();
}

void draw_all_panels(Document& doc) {
    draw_outline_panel(doc);
    draw_inspector_panel(doc);
    draw_material_panel(doc);
    draw_lights_panel(doc);
    draw_environment_panel(doc);
}

/// A scene that exercises every panel branch: lights of all kinds (one spot with inner > outer,
/// which the panel only flags), a map background without an image, fog, sun, textured material.
SceneDesc make_busy_scene() {
    SceneDesc s = make_material_chart();
    LightDesc spot;
    spot.kind = LightDesc::Kind::Spot;
    spot.inner_cone = 1.0f;
    spot.outer_cone = 0.5f;
    s.lights.push_back(spot);
    LightDesc dir;
    dir.kind = LightDesc::Kind::Directional;
    s.lights.push_back(dir);
    s.lights.push_back(LightDesc{});
    s.background.kind = BackgroundDesc::Kind::Map;
    s.background.turbidity = 50.0f;  // absurd: flagged, not changed by drawing
    s.fog.enabled = true;
    s.sun.enabled = true;
    TextureDesc checker;
    checker.kind = TextureDesc::Kind::Checker;
    s.add_texture(checker);
    if (!s.materials.empty()) {
        s.materials[0].base_color_texture.texture = 0;
        s.materials[0].normal_texture.texture = 7;  // invalid index: shown as such
        s.materials[0].interior_scattering = Vec3(1.0f);
    }
    ObjectDesc bad;
    bad.name = "bad indices";
    bad.mesh = 99;
    bad.material = 99;
    s.add_object(bad);
    return s;
}

}  // namespace

TEST_CASE("editor panels: drawing never modifies the document", "[editor][panels]") {
    HeadlessImGui gui;
    for (SceneDesc scene : {make_cornell_box(), make_busy_scene()}) {
        Document doc(std::move(scene));
        const uint64_t v0 = doc.version();
        const int n = static_cast<int>(doc.scene().objects.size());
        for (int sel = -1; sel < n; ++sel) {
            doc.select(sel);
            for (int f = 0; f < 3; ++f)
                gui.frame([&] {
                    open_everything(doc);
                    draw_all_panels(doc);
                });
        }
        CHECK(doc.version() == v0);
        CHECK(doc.undo_steps() == 0);
        CHECK_FALSE(doc.dirty());
        CHECK_FALSE(doc.edit_open());
    }
}

TEST_CASE("editor panels: opening every section reaches every widget", "[editor][panels]") {
    // Guards the test above: its open_everything() must really open the material sections.
    HeadlessImGui gui;
    Document doc(make_busy_scene());
    doc.select(0);
    auto content_height = [&] {
        // Appending to a window later in the same frame continues below its content.
        ImGui::Begin("Material");
        float y = ImGui::GetCursorPosY();
        ImGui::End();
        return y;
    };
    float closed = 0.0f, opened = 0.0f;
    gui.frame([&] {
        draw_material_panel(doc);
        closed = content_height();
    });
    for (int f = 0; f < 2; ++f)
        gui.frame([&] {
            open_everything(doc);
            draw_material_panel(doc);
            opened = content_height();
        });
    CHECK(opened > 3.0f * closed);
    CHECK(doc.undo_steps() == 0);
}

TEST_CASE("editor panels: a slider drag is one undo step and live every frame", "[editor][panels]") {
    HeadlessImGui gui;
    Document doc(make_cornell_box());
    const float r0 = doc.scene_for_edit().materials[0].roughness = 0.5f;  // the baseline
    ImVec2 lo, hi;
    auto draw = [&] {
        ImGui::SetNextWindowPos(ImVec2(10, 10));
        ImGui::SetNextWindowSize(ImVec2(400, 200));
        ImGui::Begin("test");
        edit_float(doc, "Roughness", doc.scene_for_edit().materials[0].roughness, ChangeKind::Materials, 0.0f, 1.0f);
        lo = ImGui::GetItemRectMin();
        hi = ImGui::GetItemRectMax();
        ImGui::End();
    };
    gui.mouse(0, 0, false);
    gui.frame(draw);
    const float x = 0.5f * (lo.x + hi.x), y = 0.5f * (lo.y + hi.y);
    gui.mouse(x, y, false);
    gui.frame(draw);
    gui.mouse(x, y, true);
    gui.frame(draw);
    uint64_t v = doc.version();
    int live_updates = 0;
    for (int i = 1; i <= 8; ++i) {
        gui.mouse(x + 6.0f * static_cast<float>(i), y, true);
        gui.frame(draw);
        if (doc.version() > v) ++live_updates;
        v = doc.version();
        CHECK(doc.undo_steps() == 0);  // still dragging: the step is open
    }
    CHECK(live_updates >= 6);
    CHECK(doc.scene().materials[0].roughness > r0);
    gui.mouse(x + 48.0f, y, false);
    gui.frame(draw);
    gui.frame(draw);
    CHECK_FALSE(doc.edit_open());
    CHECK(doc.undo_steps() == 1);
    CHECK(doc.undo_label() == "Roughness");
    REQUIRE(doc.undo());
    CHECK(doc.scene().materials[0].roughness == r0);
}

TEST_CASE("editor panels: a checkbox click is one undo step", "[editor][panels]") {
    HeadlessImGui gui;
    Document doc(make_cornell_box());
    const bool vis0 = doc.scene().objects[0].visible;
    ImVec2 lo, hi;
    auto draw = [&] {
        ImGui::SetNextWindowPos(ImVec2(10, 10));
        ImGui::SetNextWindowSize(ImVec2(400, 200));
        ImGui::Begin("test");
        edit_bool(doc, "Visible", doc.scene_for_edit().objects[0].visible, ChangeKind::Geometry);
        lo = ImGui::GetItemRectMin();
        hi = ImGui::GetItemRectMax();
        ImGui::End();
    };
    gui.mouse(0, 0, false);
    gui.frame(draw);
    const float x = lo.x + 0.25f * (hi.y - lo.y), y = 0.5f * (lo.y + hi.y);  // on the box
    gui.mouse(x, y, false);
    gui.frame(draw);
    gui.mouse(x, y, true);
    gui.frame(draw);
    gui.mouse(x, y, false);
    gui.frame(draw);
    gui.frame(draw);
    CHECK(doc.scene().objects[0].visible == !vis0);
    CHECK(doc.undo_steps() == 1);
    CHECK_FALSE(doc.edit_open());
    CHECK(has_any(doc.last_change(), ChangeKind::Geometry));
    REQUIRE(doc.undo());
    CHECK(doc.scene().objects[0].visible == vis0);
}

TEST_CASE("editor panels: typing a name then clicking a checkbox gives two undo steps", "[editor][panels]") {
    HeadlessImGui gui;
    Document doc(make_cornell_box());
    const std::string name0 = doc.scene().objects[0].name;
    const bool vis0 = doc.scene().objects[0].visible;
    ImVec2 text_lo, text_hi, box_lo, box_hi;
    auto draw = [&] {
        ImGui::SetNextWindowPos(ImVec2(10, 10));
        ImGui::SetNextWindowSize(ImVec2(400, 200));
        ImGui::Begin("test");
        edit_text(doc, "Name", doc.scene_for_edit().objects[0].name, ChangeKind::Metadata);
        text_lo = ImGui::GetItemRectMin();
        text_hi = ImGui::GetItemRectMax();
        edit_bool(doc, "Visible", doc.scene_for_edit().objects[0].visible, ChangeKind::Geometry);
        box_lo = ImGui::GetItemRectMin();
        box_hi = ImGui::GetItemRectMax();
        ImGui::End();
    };
    auto click = [&](float x, float y) {
        gui.mouse(x, y, false);
        gui.frame(draw);
        gui.mouse(x, y, true);
        gui.frame(draw);
        gui.mouse(x, y, false);
        gui.frame(draw);
    };
    gui.mouse(0, 0, false);
    gui.frame(draw);
    click(0.5f * (text_lo.x + text_hi.x), 0.5f * (text_lo.y + text_hi.y));
    ImGui::GetIO().AddInputCharacter('Q');
    gui.frame(draw);
    CHECK(doc.scene().objects[0].name == name0 + "Q");
    CHECK(doc.edit_open());  // still typing
    click(box_lo.x + 0.25f * (box_hi.y - box_lo.y), 0.5f * (box_lo.y + box_hi.y));
    gui.frame(draw);
    CHECK_FALSE(doc.edit_open());
    CHECK(doc.scene().objects[0].visible == !vis0);
    CHECK(doc.undo_steps() == 2);
    CHECK(doc.undo_label() == "Visible");
    REQUIRE(doc.undo());
    CHECK(doc.scene().objects[0].visible == vis0);
    CHECK(doc.scene().objects[0].name == name0 + "Q");
    REQUIRE(doc.undo());
    CHECK(doc.scene().objects[0].name == name0);
}

TEST_CASE("editor panels: dragging a rotation through 90 degrees does not jump", "[editor][panels]") {
    HeadlessImGui gui;
    Document doc(make_cornell_box());
    doc.scene_for_edit().objects[0].transform = compose_trs({1, 2, 3}, {0, 80, 0}, {1, 1, 1});
    ImVec2 lo, hi;
    float item_w = 0.0f;
    auto draw = [&] {
        ImGui::SetNextWindowPos(ImVec2(10, 10));
        ImGui::SetNextWindowSize(ImVec2(500, 300));
        ImGui::Begin("test");
        item_w = ImGui::CalcItemWidth();
        edit_transform(doc, doc.scene_for_edit().objects[0].transform, ChangeKind::Transforms);
        lo = ImGui::GetItemRectMin();  // the Scale row, the last of the three
        hi = ImGui::GetItemRectMax();
        ImGui::End();
    };
    gui.mouse(0, 0, false);
    gui.frame(draw);
    const ImGuiStyle& style = ImGui::GetStyle();
    const float row = (hi.y - lo.y) + style.ItemSpacing.y;
    const float comp_w = (item_w - 2.0f * style.ItemInnerSpacing.x) / 3.0f;
    const float x = lo.x + comp_w * 1.5f + style.ItemInnerSpacing.x;  // the Y angle
    const float y = 0.5f * (lo.y + hi.y) - row;                       // the Rotate row
    gui.mouse(x, y, false);
    gui.frame(draw);
    gui.mouse(x, y, true);
    gui.frame(draw);
    for (int i = 1; i <= 8; ++i) {  // 0.5 degree per pixel: +40 degrees in all
        gui.mouse(x + 10.0f * static_cast<float>(i), y, true);
        gui.frame(draw);
    }
    gui.mouse(x + 80.0f, y, false);
    gui.frame(draw);
    gui.frame(draw);
    const Mat4d want = compose_trs({1, 2, 3}, {0, 120, 0}, {1, 1, 1});
    const Mat4d& got = doc.scene().objects[0].transform;
    double err = 0.0;
    for (int c = 0; c < 4; ++c) err = std::max(err, glm::length(got[c] - want[c]));
    CHECK(err < 1e-3);
    CHECK(doc.undo_steps() == 1);
    REQUIRE(doc.undo());
    CHECK(doc.scene().objects[0].transform == compose_trs({1, 2, 3}, {0, 80, 0}, {1, 1, 1}));
}

TEST_CASE("editor panels: the outline of a 20000-object scene stays interactive", "[editor][panels]") {
    HeadlessImGui gui;
    SceneDesc s;
    for (int i = 0; i < 20000; ++i) {
        ObjectDesc o;
        o.name = "object " + std::to_string(i);
        o.shape = ShapeKind::Sphere;
        s.add_object(o);
    }
    Document doc(std::move(s));
    doc.select(15000);  // far down the list: the outline scrolls to it
    gui.frame([&] { draw_outline_panel(doc); });
    auto t0 = std::chrono::steady_clock::now();
    const int frames = 20;
    for (int f = 0; f < frames; ++f) gui.frame([&] { draw_outline_panel(doc); });
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / frames;
    INFO("outline frame " << ms << " ms");
    CHECK(ms < 2.0);  // measured: 0.05 ms; drawing every row instead took 6.8 ms
    CHECK(doc.undo_steps() == 0);
}
