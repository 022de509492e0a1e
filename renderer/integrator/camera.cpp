#include "renderer/integrator/camera.h"

#include <cmath>

#include "renderer/sampling/sampling.h"

namespace ptcr {

Camera::Camera(const CameraDesc& desc, int width, int height) : width_(width), height_(height) {
    Vec3d f = desc.target - desc.position;
    if (!(glm::length(f) > 0.0)) f = {0, 0, -1};
    f = glm::normalize(f);
    Vec3d up = desc.up;
    Vec3d r = glm::cross(f, up);
    if (!(glm::length(r) > 1e-9)) r = glm::cross(f, std::fabs(f.y) < 0.9 ? Vec3d(0, 1, 0) : Vec3d(1, 0, 0));
    r = glm::normalize(r);
    Vec3d u = glm::cross(r, f);
    world_position_ = desc.position;
    origin_ = Vec3(desc.position);
    forward_ = Vec3(f);
    right_ = Vec3(r);
    up_ = Vec3(u);
    double vfov = glm::clamp(desc.vfov_deg, 1e-3, 179.0);
    tan_half_v_ = static_cast<float>(std::tan(0.5 * glm::radians(vfov)));
    aspect_ = static_cast<float>(width) / static_cast<float>(height);
    lens_radius_ = static_cast<float>(effective_aperture_radius(desc));
    double fd = desc.focus_distance > 0.0 ? desc.focus_distance : glm::length(desc.target - desc.position);
    focus_distance_ = static_cast<float>(fd > 0.0 ? fd : 1.0);
}

void Camera::set_render_origin(const Vec3d& origin) { origin_ = Vec3(world_position_ - origin); }

Ray Camera::generate_ray(float fx, float fy, Vec2 u_lens) const {
    float sx = (2.0f * fx / static_cast<float>(width_) - 1.0f) * tan_half_v_ * aspect_;
    float sy = (1.0f - 2.0f * fy / static_cast<float>(height_)) * tan_half_v_;
    Vec3 d = forward_ + sx * right_ + sy * up_;  // forward component 1: the plane at distance 1
    if (lens_radius_ <= 0.0f) return {origin_, glm::normalize(d)};
    Vec2 lens = lens_radius_ * sample_uniform_disk_concentric(u_lens);
    Vec3 p_focus = origin_ + focus_distance_ * d;
    Vec3 o = origin_ + lens.x * right_ + lens.y * up_;
    return {o, glm::normalize(p_focus - o)};
}

}  // namespace ptcr
