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

void App::on_scroll(double dy) { scroll_ += dy; }

std::optional<SurfaceInteraction> App::pick(double px, double py, Ray* ray_out) const {
    auto scene = ctrl_.baked_scene();
    if (!scene || win_w_ <= 0 || win_h_ <= 0) return std::nullopt;
    CameraDesc c = cam_.camera();
    c.fstop = 0.0;  // the centre of the lens
    c.aperture_radius = 0.0;
    Camera camera(c, win_w_, win_h_);
    Ray ray = camera.generate_ray(static_cast<float>(px), static_cast<float>(py), Vec2(0.5f));
    if (ray_out) *ray_out = ray;
    return scene->intersect(ray);
}

void App::autofocus() {
    auto hit = pick(0.5 * win_w_, 0.5 * win_h_);
    if (hit) cam_.focus_distance = std::max(1e-4, static_cast<double>(hit->t));
}

void App::frame_selection() {
    Aabb3d b = doc_->selected() >= 0 ? object_world_bounds(doc_->scene(), doc_->selected())
                                     : scene_world_bounds(doc_->scene());
    if (!b.empty()) cam_.frame(b.lo, b.hi, win_h_ > 0 ? double(win_w_) / double(win_h_) : 1.0);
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
    if (fly_collide_) {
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
    const bool ctrl = io.KeyCtrl, shift = io.KeyShift, alt = io.KeyAlt;

    if (scroll_ != 0.0) {
        if (fly_mode_) cam_.fly_speed *= std::pow(1.25, scroll_);
        else cam_.zoom(scroll_);
        scroll_ = 0.0;
    }

    auto ndc = [&](double x, double y) {
        return Vec2(static_cast<float>(2.0 * x / std::max(1, win_w_) - 1.0),
                    static_cast<float>(1.0 - 2.0 * y / std::max(1, win_h_)));
    };

    if (drag_ == Drag::None) {
        if (io.WantCaptureMouse) return;
        for (int b : {0, 1, 2}) {
            if (!ImGui::IsMouseClicked(b)) continue;
            drag_button_ = b;
            press_x_ = last_x_ = mx;
            press_y_ = last_y_ = my;
            drag_ = Drag::Pending;
            if (fly_mode_ && b != 0) drag_ = Drag::Look;
            else if (b == 2) drag_ = shift ? Drag::Pan : Drag::Orbit;  // Blender: MMB orbit, Shift+MMB pan
            else if (b == 1) drag_ = Drag::Pan;
            else if (alt) drag_ = Drag::Orbit;
            else if (shift) drag_ = Drag::Pan;
            else if (!ctrl && doc_->selected() >= 0) {
                // Pressing on the selected object starts moving it.
                Ray ray;
                auto hit = pick(mx, my, &ray);
                if (hit && hit->info.object == doc_->selected()) {
                    drag_ = Drag::Move;
                    drag_pivot_ = Vec3d(ray.o) + Vec3d(ray.d) * static_cast<double>(hit->t);
                    drag_start_transform_ = doc_->scene().objects[static_cast<size_t>(doc_->selected())].transform;
                    drag_moved_object_ = false;
                }
            }
            break;
        }
        return;
    }

    const bool down = ImGui::IsMouseDown(drag_button_);
    const double dx = mx - last_x_, dy = my - last_y_;
    const double moved = std::hypot(mx - press_x_, my - press_y_);
    last_x_ = mx;
    last_y_ = my;
    switch (drag_) {
        case Drag::Pending:
            if (moved > kClickSlop) drag_ = Drag::Orbit;  // LMB drag on the background orbits
            break;
        case Drag::Orbit: cam_.orbit(dx, dy); break;
        case Drag::Pan: cam_.pan(dx, dy, win_h_); break;
        case Drag::Look: cam_.look(dx, dy); break;
        case Drag::Move:
            if (moved > 1.0 && doc_->selected() >= 0) {
                const double aspect = double(std::max(1, win_w_)) / double(std::max(1, win_h_));
                Mat4d t = drag_in_view_plane(drag_start_transform_, cam_.camera(), aspect, ndc(press_x_, press_y_),
                                             ndc(mx, my), drag_pivot_);
                doc_->set_object_transform(doc_->selected(), t, drag_moved_object_);
                drag_moved_object_ = true;
            }
            break;
        case Drag::None: break;
    }
    if (!down) {
        const bool click = moved <= kClickSlop && drag_button_ == 0 && (drag_ == Drag::Pending || drag_ == Drag::Move);
        if (click) {
            auto hit = pick(mx, my);
            if (ctrl) {
                // Ctrl+click focuses the lens on the point under the cursor.
                if (hit) {
                    Ray ray;
                    pick(mx, my, &ray);
                    const double along = static_cast<double>(hit->t) *
                                         glm::dot(glm::normalize(Vec3d(ray.d)), cam_.forward());
                    cam_.focus_distance = std::max(1e-4, along);
                    autofocus_ = false;
                }
            } else {
                const int obj = hit ? hit->info.object : -1;
                doc_->select(obj < static_cast<int>(doc_->scene().objects.size()) ? obj : -1);
            }
        }
        drag_ = Drag::None;
        drag_button_ = -1;
    }
}

void App::handle_keys() {
    ImGuiIO& io = ImGui::GetIO();
    std::vector<KeyPress> presses;
    presses.swap(key_presses_);
    if (io.WantCaptureKeyboard) return;
    for (const KeyPress& kp : presses) {
        const bool ctrl = (kp.mods & GLFW_MOD_CONTROL) != 0, shift = (kp.mods & GLFW_MOD_SHIFT) != 0;
        const int k = kp.key;
        if (k == GLFW_KEY_ESCAPE) {
            // Esc backs out one level: fly mode, then the selection, then the viewer.
            if (fly_mode_) fly_mode_ = false;
            else if (doc_->selected() >= 0) doc_->select(-1);
            else request_quit();
        }
        if (k == GLFW_KEY_F1) panels_.all_hidden = !panels_.all_hidden;
        if (k == GLFW_KEY_TAB) fly_mode_ = !fly_mode_;
        if (k == GLFW_KEY_F12) screenshot_render();
        if (k == GLFW_KEY_P && !ctrl) paused_ = !paused_;
        if (fly_mode_) continue;  // letters, Space and Ctrl drive the camera
        if (ctrl && k == GLFW_KEY_Z) {
            if (shift) doc_->redo();
            else doc_->undo();
        }
        if (ctrl && k == GLFW_KEY_Y) doc_->redo();
        if (ctrl && k == GLFW_KEY_D && doc_->selected() >= 0) doc_->duplicate_object(doc_->selected());
        if (ctrl && k == GLFW_KEY_S) {
            if (!saves_in_place(doc_->path()) || shift) {
                dialog_purpose_ = DialogPurpose::SaveAs;
                file_dialog_.open("Save scene as", {".json"}, true, save_as_default(doc_->path()));
            } else {
                save_as(doc_->path());
            }
        }
        if (ctrl && k == GLFW_KEY_O) {
            dialog_purpose_ = DialogPurpose::Open;
            file_dialog_.open("Open scene", {".gltf", ".glb", ".obj", ".json", ".scn"}, false, doc_->path());
        }
        if (!ctrl && k == GLFW_KEY_F) frame_selection();
        if ((k == GLFW_KEY_DELETE || k == GLFW_KEY_X) && !ctrl && doc_->selected() >= 0)
            doc_->delete_object(doc_->selected());
    }
}

}  // namespace ptcr::ui
