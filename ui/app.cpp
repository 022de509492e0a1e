#include "ui/app.h"

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "engine/editor/manipulate.h"
#include "ui/panels/edit_widgets.h"
#include "ui/screenshot.h"

namespace ptcr::ui {

namespace {
using Clock = std::chrono::steady_clock;

App* app_of(GLFWwindow* w) { return static_cast<App*>(glfwGetWindowUserPointer(w)); }

// Equal for rendering: the focus distance only matters with an open lens.
bool same_camera(const CameraDesc& a, const CameraDesc& b) {
    const bool lens = a.fstop > 0.0 || a.aperture_radius > 0.0;
    return a.position == b.position && a.target == b.target && a.up == b.up && a.vfov_deg == b.vfov_deg &&
           a.fstop == b.fstop && a.aperture_radius == b.aperture_radius &&
           (!lens || a.focus_distance == b.focus_distance);
}
}  // namespace

App::App(const ViewerOptions& opt) : opt_(opt), ctrl_(5) { view_.rs.threads = opt.threads; }

App::~App() {
    if (window_) {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
        display_.reset();  // GL objects go while the context exists
        glfwDestroyWindow(window_);
    }
    glfwTerminate();
}

Failure App::init() {
    glfwSetErrorCallback([](int code, const char* text) { std::fprintf(stderr, "glfw error %d: %s\n", code, text); });
    if (!glfwInit()) {
        return std::string("cannot initialise GLFW (no display? set DISPLAY or run under xvfb-run)");
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    window_ = glfwCreateWindow(opt_.width, opt_.height, "PTCR", nullptr, nullptr);
    if (!window_) {
        return std::string("cannot create an OpenGL 3.3 core window");
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(0);  // the frame-rate cap paces the loop
    glfwSetWindowUserPointer(window_, this);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini left in the working directory
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 4.0f;
    ImGui::GetStyle().Colors[ImGuiCol_WindowBg].w = 0.88f;
    ImGui_ImplGlfw_InitForOpenGL(window_, true);  // installs its callbacks, chaining ours
    ImGui_ImplOpenGL3_Init("#version 330 core");
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double dx, double dy) {
        ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
        if (!ImGui::GetIO().WantCaptureMouse) app_of(w)->on_scroll(dy);
    });
    // Sizes come from callbacks: querying them every frame is an X server round trip each.
    glfwGetFramebufferSize(window_, &size_.fb_w, &size_.fb_h);
    glfwGetWindowSize(window_, &size_.win_w, &size_.win_h);
    glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int width, int height) { app_of(w)->on_framebuffer_size(width, height); });
    glfwSetWindowSizeCallback(window_, [](GLFWwindow* w, int width, int height) { app_of(w)->on_window_size(width, height); });
    // Key presses are queued as events: a tap shorter than a frame still counts.
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int scancode, int action, int mods) {
        ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
        if (action == GLFW_PRESS) app_of(w)->on_key(key, mods);
    });
    glfwSetDropCallback(window_, [](GLFWwindow* w, int n, const char** paths) { app_of(w)->on_drop(n, paths); });

    display_ = std::make_unique<GlDisplay>();
    if (Failure f = display_->init()) return f;

    // The first scene loads in the background like any other: the window answers at once.
    SceneDesc empty;
    empty.name = "empty";
    replace_document(std::move(empty), std::string());
    loads_.initial = true;
    start_load(opt_.scene, LoadJob::Mode::Replace);
    return std::nullopt;
}

void App::replace_document(SceneDesc scene, const std::string& path, std::shared_ptr<const SceneDesc> render_copy) {
    const std::string title = "PTCR - " + (path.empty() ? scene.name : path);
    doc_ = std::make_unique<Document>(std::move(scene), path);
    ++sync_.doc_generation;
    sync_.scene_dirty = true;
    sync_.seen_version = ~uint64_t(0);
    if (render_copy) {
        // The renderer gets the loader's copy now; the document's version 0 is what it shows.
        sync_.seen_version = doc_->version();
        static_cast<void>(doc_->take_changes());
        ctrl_.set_scene(std::move(render_copy), SceneVersion{sync_.doc_generation, sync_.seen_version}.key(),
                        doc_->selected());
        sync_.scene_dirty = false;
    }
    // The viewer camera: the scene's first camera, or one framing the scene.
    if (!doc_->scene().cameras.empty()) {
        cam_.reset(doc_->scene().cameras.front());
    } else {
        Aabb3d b = scene_world_bounds(doc_->scene());
        const double aspect = size_.aspect(1.6);
        cam_.reset(CameraController::framing(b.empty() ? Vec3d(-1) : b.lo, b.empty() ? Vec3d(1) : b.hi, 40.0, aspect));
    }
    if (doc_->scene().settings.max_bounces > 0) view_.rs.integrator.max_bounces = doc_->scene().settings.max_bounces;
    view_.rs.integrator.roulette_depth = doc_->scene().settings.roulette_depth;
    view_.rs.integrator.sampler = doc_->scene().settings.sampler;
    if (window_) glfwSetWindowTitle(window_, title.c_str());
}

int App::run() {
    if (Failure f = init()) {
        std::fprintf(stderr, "error: %s\n", f->c_str());
        return 1;
    }
    clock_.start(Clock::now());
    bool screenshot_taken = false;
    while (!quit_) {
        clock_.begin_frame(Clock::now());
        glfwPollEvents();
        if (glfwWindowShouldClose(window_)) {
            glfwSetWindowShouldClose(window_, GLFW_FALSE);
            request_quit();
        }
        frame();
        if (exit_code_ != 0) break;
        const bool exiting = opt_.exit_after > 0.0 && clock_.seconds_since_start(Clock::now()) >= opt_.exit_after;
        if (exiting && !opt_.screenshot.empty()) {
            if (auto e = save_framebuffer_png(opt_.screenshot, size_.fb_w, size_.fb_h)) {
                std::fprintf(stderr, "error: %s\n", e->c_str());
                return 1;
            }
            screenshot_taken = true;
        }
        glfwSwapBuffers(window_);
        const auto t1 = Clock::now();
        if (exiting) break;
        // Frame-rate cap: sleep away the rest of the frame.
        if (view_.fps_cap > 0) {
            auto next = clock_.frame_start + std::chrono::microseconds(1000000 / view_.fps_cap);
            if (next > Clock::now()) std::this_thread::sleep_until(next);
        }
        clock_.end_frame(t1, Clock::now());
    }
    if (exit_code_ != 0) return exit_code_;
    if (!opt_.quiet) {
        RenderStats s = ctrl_.stats();
        std::printf("viewer: UI frame work (after 10 warm-up frames; frame-rate cap %d) %s; last bake %.2f s; %llu spp, %.2f Mrays/s\n",
                    view_.fps_cap, clock_.times.summary().c_str(), s.last_bake_seconds, static_cast<unsigned long long>(s.spp), s.mrays_per_s);
        if (screenshot_taken) std::printf("screenshot: %s (%dx%d)\n", opt_.screenshot.c_str(), size_.fb_w, size_.fb_h);
        const SceneDesc& sc = doc_->scene();
        const int sel = doc_->selected();
        static const char* kBackgrounds[] = {"constant", "map", "sky"};
        std::printf("scene: %zu objects, %zu materials, %zu lights, %s background, sun %s; selected: %s%s\n",
                    sc.objects.size(), sc.materials.size(), sc.lights.size(),
                    kBackgrounds[static_cast<int>(sc.background.kind)], sc.sun.enabled ? "on" : "off",
                    sel >= 0 ? sc.objects[static_cast<size_t>(sel)].name.c_str() : "none",
                    outline_.shown ? " (outlined)" : "");
        if (outline_.shown)
            std::printf("outline: %dx%d mask, traced in %.0f ms\n", outline_.shown->width, outline_.shown->height,
                        outline_.shown->trace_ms);
    }
    return 0;
}

void App::frame() {
    const auto t_frame_begin = Clock::now();
    poll_load();
    if (!loads_.startup_done && !loads_.initial && !loads_.job) run_startup_actions();
    if (loads_.startup_done && !loads_.select_done && loads_.idle()) {
        loads_.select_done = true;
        if (!opt_.select.empty()) {
            const auto& objs = doc_->scene().objects;
            auto it = std::find_if(objs.begin(), objs.end(), [&](const ObjectDesc& o) { return o.name == opt_.select; });
            if (it != objs.end()) doc_->select(static_cast<int>(it - objs.begin()));
            else message("--select: no object named '" + opt_.select + "'", true);
        }
    }
    const double load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_frame_begin).count();

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();

    if (!view_.panels.all_hidden) {
        draw_menu();
        draw_panels();
    }
    draw_modals();
    // An edit step left open by a widget closes once nothing is active, also when F1 hides
    // every panel (the panels call this themselves only while they are drawn).
    close_idle_edit(*doc_);
    handle_keys();
    handle_mouse();
    if (view_.fly_mode) fly_step(clock_.frame_dt);
    const auto t_sync = Clock::now();
    sync_render();
    const double sync_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_sync).count();
    draw_overlay();

    static const bool profile = std::getenv("PTCR_VIEW_PROFILE") != nullptr;
    auto tp0 = Clock::now();
    if (profile) glFinish();
    auto tp1 = Clock::now();
    glViewport(0, 0, size_.fb_w, size_.fb_h);
    glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    display_->draw(0, 0, size_.fb_w, size_.fb_h, view_.disp);
    if (outline_.shown && display_->has_image()) {
        static const float orange[4] = {1.0f, 0.62f, 0.12f, 1.0f};
        const auto& m = *outline_.shown;  // the outline lies within two pixels of the mask's rectangle
        display_->draw_outline(0, 0, size_.fb_w, size_.fb_h, m.x0 - 2, m.y0 - 2, m.x1 + 2, m.y1 + 2, orange);
    }
    if (profile) glFinish();
    auto tp2 = Clock::now();
    ImGui::Render();
    glViewport(0, 0, size_.fb_w, size_.fb_h);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (profile) {
        glFinish();
        auto tp3 = Clock::now();
        auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
        std::fprintf(stderr, "profile: ui %.1f ms (load pickup %.1f, scene sync and upload %.1f), image draw %.1f ms, imgui draw %.1f ms\n",
                     ms(t_frame_begin, tp1), load_ms, sync_ms, ms(tp1, tp2), ms(tp2, tp3));
    }
    static_cast<void>(tp0);
}

// Sends the current state to the render controller and picks up new images.
void App::sync_render() {
    if (doc_->version() != sync_.seen_version) {
        ChangeKind k = doc_->take_changes();
        const bool first = sync_.seen_version == ~uint64_t(0);
        sync_.seen_version = doc_->version();
        if (first || has_any(k, ChangeKind::Materials | ChangeKind::Transforms | ChangeKind::Geometry |
                                    ChangeKind::Lighting | ChangeKind::Settings))
            sync_.scene_dirty = true;
    }
    // The copy handed to the bake costs time on this thread for big meshes (the dragon: tens
    // of ms), so while a bake is still pending only the newest version is sent afterwards.
    if (sync_.scene_dirty && !ctrl_.bake_pending()) {
        ctrl_.set_scene(std::make_shared<const SceneDesc>(doc_->scene()),
                        SceneVersion{sync_.doc_generation, sync_.seen_version}.key(), doc_->selected());
        sync_.scene_dirty = false;
    }
    if (view_.autofocus) autofocus();
    const CameraDesc c = cam_.camera();
    if (!sync_.camera_sent || !same_camera(c, sync_.sent_camera)) {
        static const bool trace = std::getenv("PTCR_VIEW_TRACE_CAMERA") != nullptr;
        if (trace)
            std::fprintf(stderr, "camera: eye %.6f %.6f %.6f target %.6f %.6f %.6f\n", c.position.x, c.position.y,
                         c.position.z, c.target.x, c.target.y, c.target.z);
        ctrl_.set_camera(c);
        sync_.sent_camera = c;
        sync_.camera_sent = true;
    }
    const float s = std::clamp(view_.resolution_scale, 0.05f, 2.0f);
    ctrl_.set_resolution(std::max(1, static_cast<int>(std::lround(size_.fb_w * s))),
                         std::max(1, static_cast<int>(std::lround(size_.fb_h * s))));
    ctrl_.set_settings(view_.rs);
    ctrl_.set_paused(view_.paused);

    DisplayImage img = ctrl_.image();
    if (img.film && img.serial != sync_.shown_serial) {
        display_->upload(*img.film);
        sync_.shown_serial = img.serial;
        sync_.shown_preview = img.preview;
    }
    update_outline();
}

// Asks the mask thread for the selection's mask in the current view (at half the framebuffer's
// resolution) and uploads the newest one it finished. Never waits for it.
void App::update_outline() {
    int sel = view_.show_outline ? doc_->selected() : -1;
    auto scene = sel >= 0 ? ctrl_.baked_scene() : nullptr;
    // Half the framebuffer's resolution; a quarter while the view moves, so that the outline
    // keeps up with an orbit (coarser, like the render's preview).
    const CameraDesc view = cam_.camera();
    if (!same_camera(view, outline_.camera)) {
        outline_.camera = view;
        outline_.camera_changed = Clock::now();
    }
    const bool moving = Clock::now() - outline_.camera_changed < std::chrono::milliseconds(300);
    int mw = std::max(1, size_.fb_w / (moving ? 4 : 2)), mh = std::max(1, size_.fb_h / (moving ? 4 : 2));
    if (scene && !view_.rs.use_bvh) {
        // Brute force tests every primitive per ray: keep the mask to ~3e8 tests, or go without.
        const double prims = double(scene->triangle_count() + scene->sphere_count()) + 1.0;
        const double shrink = std::sqrt(std::max(1.0, double(mw) * double(mh) * prims / 3e8));
        mw = static_cast<int>(mw / shrink);
        mh = static_cast<int>(mh / shrink);
        if (mw * mh < 4000) sel = -1;
    }
    outline_.mask.request(sel >= 0 ? scene : nullptr, view, std::max(1, mw), std::max(1, mh), sel);
    auto m = outline_.mask.result();
    // A mask of an object that is no longer selected (or of a deleted one) is not shown, nor one
    // of a view left more than a moment ago (orbiting a heavy mesh: the trace lags the camera).
    if (m && (m->object != sel || m->object >= static_cast<int>(doc_->scene().objects.size()))) m.reset();
    if (m && !same_camera(m->camera, view) && Clock::now() - m->requested > std::chrono::milliseconds(200))
        m.reset();
    if (m != outline_.shown) {
        if (m) display_->upload_mask(m->width, m->height, m->outline.data());
        else display_->upload_mask(0, 0, nullptr);
        outline_.shown = std::move(m);
    }
}

// The selection outline itself is drawn in GL from the mask (frame()); here only the name.
void App::draw_overlay() {
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const float win_w = static_cast<float>(size_.win_w), win_h = static_cast<float>(size_.win_h);
    if (outline_.shown && !outline_.shown->empty() && size_.win_w > 0 && size_.win_h > 0) {
        const auto& m = *outline_.shown;
        const float sx = win_w / static_cast<float>(m.width);
        const float sy = win_h / static_cast<float>(m.height);
        const std::string& name = doc_->scene().objects[static_cast<size_t>(m.object)].name;
        const float x = std::max(4.0f, static_cast<float>(m.x0) * sx);
        const float y = std::max(22.0f, static_cast<float>(m.y0) * sy - 18.0f);
        dl->AddText(ImVec2(x + 1.0f, y + 1.0f), IM_COL32(0, 0, 0, 160), name.c_str());
        dl->AddText(ImVec2(x, y), IM_COL32(255, 170, 40, 240), name.c_str());
    }
    // Until the first image of a new scene is shown, say why the view is empty or old.
    // (A scene version names its document: ui/scene_version.h; edits re-bake silently.)
    uint64_t baked_version = 0;
    const bool baked_new = ctrl_.baked_scene(&baked_version) && SceneVersion::from_key(baked_version).generation == sync_.doc_generation;
    const std::optional<LoadJob>& load = loads_.job;
    if ((load && load->mode != LoadJob::Mode::Environment) || (!baked_new && !ctrl_.bake_diagnostics().has_errors())) {
        const std::string what = load ? "loading " + std::filesystem::path(load->path).filename().string() + " ..."
                                      : std::string("preparing the scene ...");
        const ImVec2 size = ImGui::CalcTextSize(what.c_str());
        const ImVec2 at(0.5f * (win_w - size.x), 0.5f * win_h);
        dl->AddRectFilled(ImVec2(at.x - 10, at.y - 6), ImVec2(at.x + size.x + 10, at.y + size.y + 6), IM_COL32(0, 0, 0, 150), 4.0f);
        dl->AddText(at, IM_COL32(230, 230, 230, 255), what.c_str());
    }
    if (sync_.shown_preview) dl->AddText(ImVec2(10.0f, win_h - 22.0f), IM_COL32(255, 255, 255, 200), "preview");
    if (view_.fly_mode)
        dl->AddText(ImVec2(10.0f, win_h - 40.0f), IM_COL32(120, 220, 255, 230),
                    "FLY: WASD move, Space/Ctrl up/down, Shift fast, arrows or RMB drag look, Tab exits");
}

int run_viewer(const ViewerOptions& options) {
    App app(options);
    return app.run();
}

}  // namespace ptcr::ui
