// The outline's "Add Sphere" button, driven by real mouse clicks on a headless Dear ImGui
// context, places the new sphere in front of the view camera the viewer passes in
// (OutlineActions::view), not in front of the scene's own first camera.
#include <imgui.h>

#include <catch2/catch.hpp>

#include "engine/builtin_scenes.h"
#include "engine/editor/document.h"
#include "engine/editor/manipulate.h"
#include "ui/panels/scene_panels.h"

using namespace ptcr;
using namespace ptcr::ui;

namespace {
struct Gui {
    Gui() {
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(1280, 800);
        io.IniFilename = nullptr;
        io.DeltaTime = 1.0f / 60.0f;
        unsigned char* px = nullptr;
        int w = 0, h = 0;
        io.Fonts->GetTexDataAsRGBA32(&px, &w, &h);
    }
    ~Gui() { ImGui::DestroyContext(); }
    Gui(const Gui&) = delete;
    Gui& operator=(const Gui&) = delete;
};
}  // namespace

TEST_CASE("viewer outline: Add Sphere places the sphere in front of the view camera", "[viewer][panels]") {
    Gui gui;
    Document doc(make_cornell_box());
    REQUIRE_FALSE(doc.scene().cameras.empty());
    // A view looking along +X from far away: nowhere near the scene camera's view.
    CameraDesc view = doc.scene().cameras.front();
    view.position = Vec3d(-40.0, 3.0, 7.0);
    view.target = Vec3d(-30.0, 3.0, 7.0);
    view.up = Vec3d(0.0, 1.0, 0.0);
    const size_t n0 = doc.scene().objects.size();
    auto frame = [&](float x, float y, bool down) {
        ImGuiIO& io = ImGui::GetIO();
        io.MousePos = ImVec2(x, y);
        io.MouseDown[0] = down;
        ImGui::NewFrame();
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(400, 300));
        OutlineActions actions;
        actions.view = &view;
        actions.view_aspect = 1.6;
        draw_outline_panel(doc, nullptr, &actions);
        ImGui::Render();
    };
    frame(0, 0, false);
    // The "Add" row is the first line under the title bar; click along it until a button hits.
    const float y = ImGui::GetFrameHeight() + ImGui::GetStyle().WindowPadding.y + 0.5f * ImGui::GetFrameHeight();
    for (float x = 20.0f; x < 300.0f && doc.scene().objects.size() == n0; x += 5.0f) {
        frame(x, y, false);
        frame(x, y, true);
        frame(x, y, false);
    }
    REQUIRE(doc.scene().objects.size() == n0 + 1);
    const int added = static_cast<int>(n0);
    const Aabb3d b = object_world_bounds(doc.scene(), added);
    REQUIRE_FALSE(b.empty());
    // Whatever button was hit (sphere, box or quad), it sits on the view's axis, ahead of it.
    const ViewBasis v = view_basis(view, 1.6);
    const Vec3d p = project(v, b.center());
    CHECK(p.z > 0.0);
    CHECK(std::abs(p.x) < 0.2);
    CHECK(std::abs(p.y) < 0.2);
    CHECK(b.center().x > view.position.x);
    CHECK(b.center().x < view.target.x + 30.0);
}
