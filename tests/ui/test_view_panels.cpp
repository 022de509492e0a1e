// The viewer's own panels (ui/panels/view_panels.h) on a headless Dear ImGui context (no
// window, no GL): every click in the Render panel is reported as what the controller will do
// with it, the Display panel never touches what the renderer is sent, the Camera panel asks
// the viewer for what it cannot do, and the text panels say what they should.
#include <imgui.h>
#include <imgui_internal.h>  // FindWindowByName: which windows a frame drew

#include <algorithm>
#include <catch2/catch.hpp>
#include <functional>
#include <string>
#include <vector>

#include "engine/builtin_scenes.h"
#include "ui/panels/view_panels.h"
#include "headless_imgui.h"

using namespace ptcr;
using namespace ptcr::ui;
using ptcr::ui::test::HeadlessImGui;
using ptcr::ui::test::window_rect;

namespace {

/// Clicks down the window `name` at `x`, every 4 pixels of its height below the title bar
/// (re-read after each click: clicks may resize it), calling `after` after each click.
void click_down(HeadlessImGui& gui, const char* name, float x, const std::function<void()>& draw,
                const std::function<void()>& after) {
    ImGui::GetIO().MouseDoubleClickTime = 0.0f;  // clicks 4 frames apart are single clicks
    test::WindowRect r;
    gui.frame([&] {
        draw();
        r = window_rect(name);
    });
    for (float y = r.pos.y + ImGui::GetFrameHeight() + 2.0f; y < r.pos.y + r.size.y - 4.0f; y += 4.0f) {
        gui.click(x, y, draw);
        after();
        gui.frame([&] {
            draw();
            r = window_rect(name);
        });
    }
}

/// The widget column's x positions of a panel with 150-pixel items: its left end, middle, and
/// the "+" button of an InputInt / InputFloat at its right end.
std::vector<float> widget_columns(const char* name, const std::function<void()>& draw, HeadlessImGui& gui) {
    float x0 = 0.0f, h = 0.0f;
    gui.frame([&] {
        draw();
        x0 = window_rect(name).content_x;
        h = ImGui::GetFrameHeight();
    });
    return {x0 + 6.0f, x0 + 75.0f, x0 + 150.0f - 0.5f * h};
}

bool is_active(const char* window) {
    ImGuiWindow* w = ImGui::FindWindowByName(window);
    return w && w->Active;
}

}  // namespace

TEST_CASE("view panels: the Render panel reports each change as a restart or a continuation", "[viewer][panels]") {
    HeadlessImGui gui;
    ViewState view;
    RenderChange reported = RenderChange::None;
    auto draw = [&] { reported = std::max(reported, render_panel(view)); };
    struct Event {
        ViewState before, after;
        RenderChange reported;
    };
    std::vector<Event> events;
    for (float x : widget_columns("Render", draw, gui)) {
        ViewState before = view;
        reported = RenderChange::None;
        click_down(gui, "Render", x, draw, [&] {
            events.push_back({before, view, reported});
            before = view;
            reported = RenderChange::None;
        });
    }
    bool spp_continues = false, bounces_restart = false;
    for (const Event& e : events) {
        INFO("click reported " << render_change_name(e.reported));
        CHECK(e.reported == render_change(e.before, e.after));
        CHECK(e.after.disp.exposure_ev == e.before.disp.exposure_ev);
        ViewRenderSettings only_spp = e.before.rs;
        only_spp.max_spp = e.after.rs.max_spp;
        if (e.after.rs.max_spp != e.before.rs.max_spp && only_spp == e.after.rs) {
            CHECK(e.after.rs.max_spp == e.before.rs.max_spp + 16);  // the "+" button's step
            CHECK(e.reported == RenderChange::Continues);
            spp_continues = true;
        }
        if (e.after.rs.integrator.max_bounces != e.before.rs.integrator.max_bounces) {
            CHECK(e.reported == RenderChange::Restarts);
            bounces_restart = true;
        }
    }
    CHECK(spp_continues);    // the clicks reached the "Max spp" row's "+" button
    CHECK(bounces_restart);  // and the Bounces slider
}

TEST_CASE("view panels: the Display panel never changes what the renderer is sent", "[viewer][panels]") {
    HeadlessImGui gui;
    ViewState view;
    view.rs.integrator.debug_view = DebugView::Albedo;  // "Debug views are shown raw" once denoising
    ViewDenoiseSettings denoise;
    denoise.mode = DenoiseMode::ATrous;  // with its sliders showing
    bool reported = false;
    auto draw = [&] {
        const ViewDenoiseSettings d0 = denoise;
        const bool r = display_panel(view, denoise);
        CHECK(r == !(denoise == d0));  // true exactly when the denoise settings changed
        reported |= r;
    };
    int display_changes = 0, denoise_changes = 0;
    for (float x : widget_columns("Display", draw, gui)) {
        ViewState before = view;
        ViewDenoiseSettings d_before = denoise;
        click_down(gui, "Display", x, draw, [&] {
            CHECK(render_change(before, view) == RenderChange::None);
            CHECK(view.rs == before.rs);
            display_changes += view.disp.exposure_ev != before.disp.exposure_ev ||
                               view.disp.tonemap != before.disp.tonemap || view.disp.dither != before.disp.dither;
            denoise_changes += !(denoise == d_before);
            before = view;
            d_before = denoise;
        });
    }
    CHECK(display_changes >= 2);  // the clicks reached the exposure, tone mapping or dither
    CHECK(denoise_changes >= 1);  // and the denoiser
    CHECK(reported);
}

TEST_CASE("view panels: the Camera panel changes nothing by itself and asks for framing", "[viewer][panels]") {
    HeadlessImGui gui;
    CameraController cam;
    cam.reset(make_cornell_box().cameras.front());
    cam.focus_distance = 0.0;  // "the orbit distance": shown as such, never written back
    const CameraDesc c0 = cam.camera();
    ViewState view;
    CameraPanelActions actions;
    auto draw = [&] {
        const CameraPanelActions a = camera_panel(cam, view);
        actions.scene_camera |= a.scene_camera;
        actions.frame_all |= a.frame_all;
    };
    for (int f = 0; f < 5; ++f) gui.frame(draw);
    CHECK(cam.focus_distance == 0.0);
    CHECK(cam.camera().position == c0.position);
    CHECK(cam.camera().vfov_deg == c0.vfov_deg);
    CHECK_FALSE(actions.scene_camera);
    CHECK_FALSE(actions.frame_all);

    // "Frame all" sits after "Scene camera" on its row: clicks down that column find it, and
    // they leave the camera's position to the viewer.
    float x = 0.0f;
    gui.frame([&] {
        draw();
        const ImGuiStyle& st = ImGui::GetStyle();
        x = window_rect("Camera").content_x + ImGui::CalcTextSize("Scene camera").x + 2.0f * st.FramePadding.x +
            st.ItemSpacing.x + 0.5f * ImGui::CalcTextSize("Frame all").x + st.FramePadding.x;
    });
    const ViewState v0 = view;
    click_down(gui, "Camera", x, draw, [] {});
    CHECK(actions.frame_all);
    CHECK(cam.camera().position == c0.position);
    CHECK(view.rs == v0.rs);
    // Down the left edge: the checkboxes (autofocus, fly mode) and "Scene camera".
    actions = {};
    bool fly_toggled = false, autofocus_toggled = false;
    ViewState before = view;
    click_down(gui, "Camera", widget_columns("Camera", draw, gui)[0], draw, [&] {
        fly_toggled |= view.fly_mode != before.fly_mode;
        autofocus_toggled |= view.autofocus != before.autofocus;
        before = view;
    });
    CHECK(actions.scene_camera);
    CHECK(fly_toggled);
    CHECK(autofocus_toggled);
    CHECK(cam.camera().position == c0.position);  // "Scene camera" is the viewer's to do
}

TEST_CASE("view panels: the Statistics panel says why rendering stopped", "[viewer][panels]") {
    HeadlessImGui gui;
    FrameTimes times;
    times.add(4.0f, 16.0f);
    StatsInputs in;
    in.render.width = 640;
    in.render.height = 400;
    in.render.spp = 64;
    in.render.seconds = 2.0;
    in.render.relative_error = 0.005;
    in.render.finished = true;
    auto text = [&] { return gui.frame_text([&] { stats_panel(in, times, nullptr); }); };
    for (StopReason r : {StopReason::SppLimit, StopReason::TimeLimit, StopReason::NoiseTarget}) {
        in.render.stop_reason = r;
        const std::string want = std::string("State: finished (") + stop_reason_name(r) + ")";
        CHECK(text().find(want) != std::string::npos);
    }
    in.render.paused = true;  // a paused render is "paused", whatever it stopped for before
    std::string t = text();
    CHECK(t.find("State: paused") != std::string::npos);
    CHECK(t.find("finished") == std::string::npos);
    CHECK(t.find("640 x 400: 64 spp") != std::string::npos);
    CHECK(t.find("triangles") == std::string::npos);  // no baked scene yet
    CHECK(t.find("UI 62 fps") != std::string::npos);   // 1000 / 16 ms

    in.target_noise = 0.01;  // 1 %: the 0.5 % image has reached it
    in.baked = BakedSceneCounts{12, 3, 2};
    in.shown_preview = true;
    t = text();
    CHECK(t.find("target 1 % reached") != std::string::npos);
    CHECK(t.find("12 triangles, 3 spheres, 2 lights") != std::string::npos);
    CHECK(t.find("640 x 400 (preview)") != std::string::npos);
}

TEST_CASE("view panels: the Controls panel lists the menus' shortcuts and closes", "[viewer][panels]") {
    HeadlessImGui gui;
    bool open = true;
    const std::string t = gui.frame_text([&] { help_panel(&open); });
    // The shortcuts the menus show (ui/app_menu.cpp) and the keys that leave modes.
    for (const char* key : {"Ctrl+O / Ctrl+S", "Ctrl+Z / Ctrl+Y", "Ctrl+D", "Del / X", "F1", "F12", "Tab", "Esc", "P"})
        CHECK(t.find(key) != std::string::npos);
    // The title bar's close button clears the flag.
    float x = 0.0f, y = 0.0f;
    gui.frame([&] {
        help_panel(&open);
        const test::WindowRect r = window_rect("Controls");
        const ImGuiStyle& st = ImGui::GetStyle();
        x = r.pos.x + r.size.x - st.FramePadding.x - 0.5f * ImGui::GetFontSize();
        y = r.pos.y + st.FramePadding.y + 0.5f * ImGui::GetFontSize();
    });
    gui.click(x, y, [&] {
        if (open) help_panel(&open);
    });
    CHECK_FALSE(open);
}

TEST_CASE("view panels: messages show for a while, errors until dismissed", "[viewer][panels]") {
    using Clock = MessageLog::Clock;
    const Clock::time_point t0 = Clock::now();
    MessageLog log;
    log.echo = false;
    CHECK_FALSE(log.visible(true, t0));  // nothing to show, even while loading
    log.add("opened a.json", false, t0);
    CHECK(log.visible(false, t0 + std::chrono::seconds(5)));
    CHECK_FALSE(log.visible(false, t0 + std::chrono::seconds(7)));
    CHECK(log.visible(true, t0 + std::chrono::seconds(7)));  // while loading
    log.add("b.obj: no such file", true, t0);
    CHECK(log.visible(false, t0 + std::chrono::hours(1)));
    for (int i = 0; i < 60; ++i) log.add("note " + std::to_string(i), false, t0);
    REQUIRE(log.entries.size() == MessageLog::kMaxEntries);
    CHECK(log.entries.back().text == "note 59");

    HeadlessImGui gui;
    MessageLog shown;
    shown.echo = false;
    shown.add("opened a.json", false, t0);
    shown.add("b.obj: no such file", true, t0);
    const std::string loading = "big.glb";
    const Clock::time_point later = t0 + std::chrono::hours(1);
    const std::string t = gui.frame_text([&] { CHECK(messages_panel(shown, &loading, later)); });
    CHECK(t.find("loading big.glb ...") != std::string::npos);
    CHECK(t.find("opened a.json") != std::string::npos);
    CHECK(t.find("b.obj: no such file") != std::string::npos);
    // Dismiss, under the messages, empties the log; then the window is gone.
    auto draw = [&] {
        if (!shown.entries.empty()) messages_panel(shown, nullptr, later);
    };
    click_down(gui, "Messages", widget_columns("Messages", draw, gui)[0], draw, [] {});
    CHECK(shown.entries.empty());
    CHECK_FALSE(shown.unread_error);
    gui.frame([&] { CHECK_FALSE(messages_panel(shown, nullptr, later)); });
}

TEST_CASE("view panels: the scene panels are drawn as their flags say, in the layout", "[viewer][panels]") {
    HeadlessImGui gui;
    Document doc(make_cornell_box());
    doc.select(0);
    const CameraDesc view = doc.scene().cameras.front();
    const uint64_t v0 = doc.version();
    Panels panels;  // outline and inspector shown, the others hidden
    ScenePanelActions a;
    gui.frame([&] { a = scene_panels(doc, panels, view, 1.6); });
    CHECK(is_active("Outline"));
    CHECK(is_active("Inspector"));
    CHECK_FALSE(is_active("Material"));
    CHECK_FALSE(is_active("Lights"));
    CHECK(ImGui::FindWindowByName("Outline")->Pos.x == 10.0f);
    CHECK(ImGui::FindWindowByName("Inspector")->Pos.y == 284.0f);
    panels.material = panels.lights = panels.environment = true;
    panels.outline = false;
    gui.frame([&] { a = scene_panels(doc, panels, view, 1.6); });
    CHECK_FALSE(is_active("Outline"));
    CHECK(is_active("Material"));
    CHECK(is_active("Lights"));
    CHECK(a.view_camera == -1);
    CHECK_FALSE(a.frame_selection);
    CHECK(doc.undo_steps() == 0);  // drawing changes nothing
    CHECK(doc.version() == v0);
}
