#include "ui/camera_controller.h"

#include <algorithm>
#include <cmath>

namespace ptcr::ui {

namespace {
constexpr double kMaxPitch = 1.5533;  // 89 degrees
}

void CameraController::reset(const CameraDesc& c) {
    eye_ = c.position;
    Vec3d d = c.target - c.position;
    double len = glm::length(d);
    if (!(len > 1e-9) || !std::isfinite(len)) {
        d = {0, 0, -1};
        len = 5.0;
    }
    d /= len;
    distance_ = len;
    pitch_ = std::asin(std::clamp(d.y, -1.0, 1.0));
    yaw_ = std::atan2(d.x, -d.z);
    vfov_deg = c.vfov_deg;
    fstop = c.fstop;
    focus_distance = c.focus_distance;
    fly_speed = std::max(1e-3, 0.5 * distance_);
    velocity_ = Vec3d(0.0);
}

double CameraController::fit_distance(const Vec3d& lo, const Vec3d& hi, const Vec3d& forward, const Vec3d& up_hint,
                                      double vfov_deg, double aspect, double margin_h, double margin_v) {
    const Vec3d center = 0.5 * (lo + hi);
    const double radius = 0.5 * glm::length(hi - lo);
    if (!(radius > 0.0) || !std::isfinite(radius) || !is_finite(center)) return 1.0;
    const Vec3d f = glm::normalize(forward);
    Vec3d r = glm::cross(f, up_hint);
    if (!(glm::length(r) > 1e-9)) r = glm::cross(f, Vec3d(1, 0, 0));
    r = glm::normalize(r);
    const Vec3d u = glm::cross(r, f);
    const double tan_v = std::tan(glm::radians(std::clamp(vfov_deg, 1.0, 170.0)) / 2.0);
    const double tan_h = tan_v * (aspect > 0.0 && std::isfinite(aspect) ? aspect : 1.0);
    // Corner q (relative to the centre) at depth D + q.f must satisfy |q.r| <= m tan_h (D + q.f)
    // and |q.u| <= m tan_v (D + q.f); every corner must also be in front of the eye.
    double d = 0.0;
    for (int i = 0; i < 8; ++i) {
        const Vec3d c{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
        const Vec3d q = c - center;
        const double z = glm::dot(q, f);
        d = std::max(d, std::abs(glm::dot(q, r)) / (margin_h * tan_h) - z);
        d = std::max(d, std::abs(glm::dot(q, u)) / (margin_v * tan_v) - z);
        d = std::max(d, 1e-3 * radius - z);
    }
    return std::max(d, 1e-6);
}

CameraDesc CameraController::framing(const Vec3d& lo, const Vec3d& hi, double vfov_deg, double aspect) {
    CameraDesc c;
    c.name = "viewer";
    Vec3d center = 0.5 * (lo + hi);
    if (!is_finite(center)) center = Vec3d(0.0);
    c.vfov_deg = vfov_deg;
    c.target = center;
    // From the front, 25 degrees to the right and 15 degrees above.
    const double yaw = glm::radians(25.0), pitch = glm::radians(15.0);
    const Vec3d back{std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
    c.position = center + back * fit_distance(lo, hi, -back, Vec3d(0, 1, 0), vfov_deg, aspect);
    return c;
}

Vec3d CameraController::forward() const {
    return {std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_), -std::cos(pitch_) * std::cos(yaw_)};
}
Vec3d CameraController::right() const { return {std::cos(yaw_), 0.0, std::sin(yaw_)}; }
Vec3d CameraController::up() const { return glm::cross(right(), forward()); }

void CameraController::orbit(double dx, double dy) {
    const Vec3d t = target();
    yaw_ += dx * orbit_sensitivity;
    pitch_ = std::clamp(pitch_ - dy * orbit_sensitivity, -kMaxPitch, kMaxPitch);
    eye_ = t - forward() * distance_;
}

void CameraController::pan(double dx, double dy, double viewport_height) {
    const double per_pixel = 2.0 * distance_ * std::tan(glm::radians(vfov_deg) / 2.0) / std::max(1.0, viewport_height);
    eye_ += (-dx * right() + dy * up()) * per_pixel;
}

void CameraController::zoom(double steps) {
    const Vec3d t = target();
    distance_ = std::clamp(distance_ * std::pow(0.85, steps), 1e-4, 1e7);
    eye_ = t - forward() * distance_;
}

void CameraController::frame(const Vec3d& lo, const Vec3d& hi, double aspect) {
    const Vec3d center = 0.5 * (lo + hi);
    if (!is_finite(center)) return;
    distance_ = fit_distance(lo, hi, forward(), Vec3d(0, 1, 0), vfov_deg, aspect);
    eye_ = center - forward() * distance_;
    fly_speed = std::max(1e-3, 0.5 * distance_);
}

bool CameraController::fly(const FlyInput& in, double dt, const CollisionQuery& collide) {
    dt = std::clamp(dt, 0.0, 0.1);
    // Arrow keys look around at a fixed angular speed.
    const double look_rate = 1.5 * dt;  // radians per second
    bool looked = false;
    if (in.look_left) { yaw_ -= look_rate; looked = true; }
    if (in.look_right) { yaw_ += look_rate; looked = true; }
    if (in.look_up) { pitch_ = std::min(kMaxPitch, pitch_ + look_rate); looked = true; }
    if (in.look_down) { pitch_ = std::max(-kMaxPitch, pitch_ - look_rate); looked = true; }

    Vec3d wish(0.0);
    const Vec3d f = forward(), r = right();
    if (in.forward) wish += f;
    if (in.back) wish -= f;
    if (in.right) wish += r;
    if (in.left) wish -= r;
    if (in.up) wish += Vec3d(0, 1, 0);
    if (in.down) wish -= Vec3d(0, 1, 0);
    if (glm::length(wish) > 0.0) wish = glm::normalize(wish) * fly_speed * (in.fast ? 5.0 : 1.0);
    // Exponential approach to the wished velocity: time constant 0.12 s.
    const double a = 1.0 - std::exp(-dt / 0.12);
    velocity_ += (wish - velocity_) * a;
    if (glm::length(wish) == 0.0 && glm::length(velocity_) < 1e-3 * fly_speed) velocity_ = Vec3d(0.0);
    Vec3d step = velocity_ * dt;
    double len = glm::length(step);
    if (len > 0.0 && collide) {
        const double margin = 0.02 * fly_speed + 1e-4;
        if (auto hit = collide(eye_, step / len, len + margin)) {
            step *= std::max(0.0, (*hit - margin) / len);
            velocity_ = Vec3d(0.0);
        }
    }
    eye_ += step;
    return looked || glm::length(step) > 0.0;
}

void CameraController::look(double dx, double dy) {
    yaw_ += dx * orbit_sensitivity * 0.6;
    pitch_ = std::clamp(pitch_ - dy * orbit_sensitivity * 0.6, -kMaxPitch, kMaxPitch);
}

bool CameraController::moving() const { return glm::length(velocity_) > 0.0; }

CameraDesc CameraController::camera() const {
    CameraDesc c;
    c.name = "viewer";
    c.position = eye_;
    c.target = target();
    c.up = {0, 1, 0};
    c.vfov_deg = std::clamp(vfov_deg, 1.0, 170.0);
    c.fstop = std::max(0.0, fstop);
    c.focus_distance = focus_distance > 0.0 ? focus_distance : distance_;
    return c;
}

}  // namespace ptcr::ui
