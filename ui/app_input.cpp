// Mouse and keyboard: camera navigation (orbit, pan, zoom, fly), picking, selection, dragging
// the selection in the view plane, and the keyboard shortcuts. Input that ImGui wants
// (io.WantCaptureMouse / WantCaptureKeyboard) never reaches the camera.
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "engine/editor/manipulate.h"
#include "renderer/integrator/camera.h"
#include "ui/app.h"

namespace ptcr::ui {

namespace {
constexpr double kClickSlop = 4.0;  // pixels a press may move and still count as a click
}

void App::on_scroll(double dy) { input_.scroll += dy; }

std::optional<SurfaceInteraction> App::pick(double px, double py, Ray* ray_out) const {
    auto scene = ctrl_.baked_scene();
    if (!scene || size_.win_w <= 0 || size_.win_h <= 0) return std::nullopt;
    CameraDesc c = cam_.camera();
    c.fstop = 0.0;  // the centre of the lens
    c.aperture_radius = 0.0;
    Camera camera(c, size_.win_w, size_.win_h);
    camera.set_render_origin(scene->render_origin());
    Ray ray = camera.generate_ray(static_cast<float>(px), static_cast<float>(py), Vec2(0.5f));
    if (ray_out) {  // in world space
        *ray_out = ray;
        ray_out->o = Vec3(scene->to_world(ray.o));
    }
    return scene->intersect(ray);
}

void App::autofocus() {
    auto hit = pick(0.5 * size_.win_w, 0.5 * size_.win_h);
    if (hit) cam_.focus_distance = std::max(1e-4, static_cast<double>(hit->t));
}

void App::frame_selection() {
    Aabb3d b = doc_->selected() >= 0 ? object_world_bounds(doc_->scene(), doc_->selected())
                                     : scene_world_bounds(doc_->scene());
    if (!b.empty()) cam_.frame(b.lo, b.hi, size_.aspect(1.0));
}

void App::frame_all() {
    Aabb3d b = scene_world_bounds(doc_->scene());
    if (!b.empty()) cam_.frame(b.lo, b.hi, size_.aspect(1.0));
}

void App::fly_step(double dt) {
    if (ImGui::GetIO().WantCaptureKeyboard) dt = 0.0;
    auto key = [&](int k) { return dt > 0.0 && glfwGetKey(window_, k) == GLFW_PRESS; };
    FlyInput in;
    in.forward = key(GLFW_KEY_W);
    in.back = key(GLFW_KEY_S);
    in.left = key(GLFW_KEY_A);
    in.right = key(GLFW_KEY_D);
    in.up = key(GLFW_KEY_SPACE) || key(GLFW_KEY_E);
    in.down = key(GLFW_KEY_LEFT_CONTROL) || key(GLFW_KEY_Q);
    in.fast = key(GLFW_KEY_LEFT_SHIFT) || key(GLFW_KEY_RIGHT_SHIFT);
    in.look_left = key(GLFW_KEY_LEFT);
    in.look_right = key(GLFW_KEY_RIGHT);
    in.look_up = key(GLFW_KEY_UP);
    in.look_down = key(GLFW_KEY_DOWN);
    CollisionQuery collide;
    if (view_.fly_collide) {
        auto scene = ctrl_.baked_scene();
        if (scene)
            collide = [scene](const Vec3d& o, const Vec3d& d, double max_t) -> std::optional<double> {
                Ray r{Vec3(o), Vec3(d)};
                auto hit = scene->intersect(r, static_cast<float>(max_t));
                if (!hit) return std::nullopt;
                return static_cast<double>(hit->t);
            };
    }
    cam_.fly(in, dt, collide);
}

void App::handle_mouse() {
    ImGuiIO& io = ImGui::GetIO();
    // The cursor as ImGui read it this frame (in window coordinates).
    const double mx = static_cast<double>(io.MousePos.x), my = static_cast<double>(io.MousePos.y);

    if (input_.scroll != 0.0) {
        if (view_.fly_mode) cam_.fly_speed *= std::pow(1.25, input_.scroll);
        else cam_.zoom(input_.scroll);
        input_.scroll = 0.0;
    }
    if (drag_.mode == DragState::Mode::None) {
        if (!io.WantCaptureMouse) press_mouse(mx, my);
        return;
    }

    auto ndc = [&](double x, double y) {
        return Vec2(static_cast<float>(2.0 * x / std::max(1, size_.win_w) - 1.0),
                    static_cast<float>(1.0 - 2.0 * y / std::max(1, size_.win_h)));
    };
    const bool down = ImGui::IsMouseDown(drag_.button);
    const double dx = mx - drag_.last_x, dy = my - drag_.last_y;
    const double moved = std::hypot(mx - drag_.press_x, my - drag_.press_y);
    drag_.last_x = mx;
    drag_.last_y = my;
    using Mode = DragState::Mode;
    switch (drag_.mode) {
        case Mode::Pending:
            if (moved > kClickSlop) drag_.mode = Mode::Orbit;  // LMB drag on the background orbits
            break;
        case Mode::Orbit: cam_.orbit(dx, dy); break;
        case Mode::Pan: cam_.pan(dx, dy, size_.win_h); break;
        case Mode::Look: cam_.look(dx, dy); break;
        case Mode::Move:
            if (moved > 1.0 && doc_->selected() >= 0) {
                const double aspect = double(std::max(1, size_.win_w)) / double(std::max(1, size_.win_h));
                Mat4d t = drag_in_view_plane(drag_.start_transform, cam_.camera(), aspect,
                                             ndc(drag_.press_x, drag_.press_y), ndc(mx, my), drag_.pivot);
                doc_->set_object_transform(doc_->selected(), t, drag_.moved_object);
                drag_.moved_object = true;
            }
            break;
        case Mode::None: break;
    }
    if (!down) {
        const bool click = moved <= kClickSlop && drag_.button == 0 && (drag_.mode == Mode::Pending || drag_.mode == Mode::Move);
        if (click) release_click(mx, my, io.KeyCtrl);
        drag_.release();
    }
}

// A button pressed over the view (not over a panel) starts a drag: which one depends on the
// button, the modifiers, fly mode and whether the press is on the selected object.
void App::press_mouse(double mx, double my) {
    const ImGuiIO& io = ImGui::GetIO();
    const bool ctrl = io.KeyCtrl, shift = io.KeyShift, alt = io.KeyAlt;
    using Mode = DragState::Mode;
    for (int b : {0, 1, 2}) {
        if (!ImGui::IsMouseClicked(b)) continue;
        drag_.press(b, mx, my, Mode::Pending);
        if (view_.fly_mode && b != 0) drag_.mode = Mode::Look;
        else if (b == 2) drag_.mode = shift ? Mode::Pan : Mode::Orbit;  // Blender: MMB orbit, Shift+MMB pan
        else if (b == 1) drag_.mode = Mode::Pan;
        else if (alt) drag_.mode = Mode::Orbit;
        else if (shift) drag_.mode = Mode::Pan;
        else if (!ctrl && doc_->selected() >= 0) {
            // Pressing on the selected object starts moving it.
            Ray ray;
            auto hit = pick(mx, my, &ray);
            if (hit && hit->info.object == doc_->selected()) {
                drag_.mode = Mode::Move;
                drag_.pivot = Vec3d(ray.o) + Vec3d(ray.d) * static_cast<double>(hit->t);
                drag_.start_transform = doc_->scene().objects[static_cast<size_t>(doc_->selected())].transform;
                drag_.moved_object = false;
            }
        }
        break;
    }
}

// A left click (released within kClickSlop of the press): selects what is under the cursor,
// or with Ctrl focuses the lens on it.
void App::release_click(double mx, double my, bool ctrl) {
    auto hit = pick(mx, my);
    if (ctrl) {
        // Ctrl+click focuses the lens on the point under the cursor.
        if (hit) {
            Ray ray;
            pick(mx, my, &ray);
            const double along = static_cast<double>(hit->t) * glm::dot(glm::normalize(Vec3d(ray.d)), cam_.forward());
            cam_.focus_distance = std::max(1e-4, along);
            view_.autofocus = false;
        }
    } else {
        const int obj = hit ? hit->info.object : -1;
        doc_->select(obj < static_cast<int>(doc_->scene().objects.size()) ? obj : -1);
    }
}

void App::handle_keys() {
    ImGuiIO& io = ImGui::GetIO();
    std::vector<InputQueue::KeyPress> presses;
    presses.swap(input_.key_presses);
    if (io.WantCaptureKeyboard) return;
    for (const InputQueue::KeyPress& kp : presses) {
        const bool ctrl = (kp.mods & GLFW_MOD_CONTROL) != 0, shift = (kp.mods & GLFW_MOD_SHIFT) != 0;
        const int k = kp.key;
        if (k == GLFW_KEY_ESCAPE) {
            // Esc backs out one level: fly mode, then the selection, then the viewer.
            if (view_.fly_mode) view_.fly_mode = false;
            else if (doc_->selected() >= 0) doc_->select(-1);
            else request_quit();
        }
        if (k == GLFW_KEY_F1) view_.panels.all_hidden = !view_.panels.all_hidden;
        if (k == GLFW_KEY_TAB) view_.fly_mode = !view_.fly_mode;
        if (k == GLFW_KEY_F12) screenshot_render();
        if (k == GLFW_KEY_P && !ctrl) view_.paused = !view_.paused;
        if (view_.fly_mode) continue;  // letters, Space and Ctrl drive the camera
        if (ctrl && k == GLFW_KEY_Z) {
            if (shift) doc_->redo();
            else doc_->undo();
        }
        if (ctrl && k == GLFW_KEY_Y) doc_->redo();
        if (ctrl && k == GLFW_KEY_D && doc_->selected() >= 0) doc_->duplicate_object(doc_->selected());
        if (ctrl && k == GLFW_KEY_S) {
            if (!saves_in_place(doc_->path()) || shift) {
                dialogs_.browse(DialogState::Purpose::SaveAs, "Save scene as", {".json"}, true, save_as_default(doc_->path()));
            } else {
                save_as(doc_->path());
            }
        }
        if (ctrl && k == GLFW_KEY_O) {
            dialogs_.browse(DialogState::Purpose::Open, "Open scene", {".gltf", ".glb", ".obj", ".json", ".scn"}, false,
                            doc_->path());
        }
        if (!ctrl && k == GLFW_KEY_F) frame_selection();
        if ((k == GLFW_KEY_DELETE || k == GLFW_KEY_X) && !ctrl && doc_->selected() >= 0)
            doc_->delete_object(doc_->selected());
    }
}

}  // namespace ptcr::ui
