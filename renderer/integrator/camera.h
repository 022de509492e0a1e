#pragma once
// Perspective camera: pinhole, or thin lens when the aperture is open.
#include "engine/scene_desc.h"
#include "renderer/geometry/ray.h"

namespace ptcr {

class Camera {
public:
    Camera() = default;
    /// `width` x `height` pixels; the vertical FOV is kept and the image aspect decides the
    /// horizontal one.
    Camera(const CameraDesc& desc, int width, int height);

    /// Places the camera in render space, `world - origin` (RenderScene::render_origin()),
    /// from its double-precision world position. Idempotent; RenderSession calls it.
    void set_render_origin(const Vec3d& origin);

    /// A primary ray through film position (fx, fy) in pixels (0,0 = top-left corner) with lens
    /// sample `u_lens` in [0,1)^2. The direction is normalized.
    Ray generate_ray(float fx, float fy, Vec2 u_lens) const;
    bool has_depth_of_field() const { return lens_radius_ > 0.0f; }
    /// The angle (radians) one pixel subtends at the centre of the image.
    float pixel_spread() const { return 2.0f * tan_half_v_ / static_cast<float>(height_); }
    /// The centre of the lens (pinhole position).
    const Vec3& origin() const { return origin_; }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    Vec3d world_position_{0.0};
    Vec3 origin_{0.0f}, right_{1, 0, 0}, up_{0, 1, 0}, forward_{0, 0, -1};
    float tan_half_v_ = 0.414f, aspect_ = 1.0f;
    float lens_radius_ = 0.0f, focus_distance_ = 1.0f;
    int width_ = 1, height_ = 1;
};

}  // namespace ptcr
