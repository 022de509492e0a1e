#pragma once
// The viewer's own camera (not part of the document): an orbit camera around a target and a
// fly mode with smooth acceleration. GL-free: the window code turns input into these calls.
#include <functional>
#include <optional>

#include "engine/scene_desc.h"

namespace ptcr::ui {

/// Keys held during a fly-mode frame.
struct FlyInput {
    bool forward = false, back = false, left = false, right = false, up = false, down = false;
    bool fast = false;
    bool look_left = false, look_right = false, look_up = false, look_down = false;
};

/// Distance to the first hit along a ray (origin, unit direction) within max_t, if any.
using CollisionQuery = std::function<std::optional<double>(const Vec3d& origin, const Vec3d& dir, double max_t)>;

class CameraController {
public:
    /// Starts from a scene camera (position, target, FOV, lens).
    void reset(const CameraDesc& camera);
    /// A camera looking at the box [lo, hi] from the front (+Z), a little from the right and
    /// above (so boxes read as 3D), as close as keeps all of it in a view of width / height
    /// `aspect`, whatever its size (cm-scale models too): the box fills 75% of the image height
    /// or the middle 50% of its width, the part the default panel layout leaves free.
    static CameraDesc framing(const Vec3d& lo, const Vec3d& hi, double vfov_deg, double aspect = 1.0);
    /// Distance from the centre of [lo, hi] along -forward that fits the box in the view (see
    /// framing); `margin_h` / `margin_v` are the fractions of the image width / height it may fill.
    static double fit_distance(const Vec3d& lo, const Vec3d& hi, const Vec3d& forward, const Vec3d& up_hint,
                               double vfov_deg, double aspect, double margin_h = 0.5, double margin_v = 0.75);

    /// Orbit about the target by a drag of (dx, dy) pixels.
    void orbit(double dx, double dy);
    /// Pan the target and eye in the view plane; viewport height in pixels scales the motion
    /// so that the point under the cursor at the target's depth follows the mouse.
    void pan(double dx, double dy, double viewport_height);
    /// Wheel steps: positive moves towards the target.
    void zoom(double steps);
    /// Look at the box [lo, hi] keeping the view direction (fitted as framing does).
    void frame(const Vec3d& lo, const Vec3d& hi, double aspect = 1.0);
    /// Fly mode: move with the held keys for dt seconds, with smooth acceleration. Returns true
    /// if the camera moved. `collide` (optional) stops the eye short of the scene's surfaces.
    bool fly(const FlyInput& in, double dt, const CollisionQuery& collide = {});
    /// Fly mode mouse look by (dx, dy) pixels.
    void look(double dx, double dy);
    bool moving() const;  ///< fly velocity not yet decayed

    CameraDesc camera() const;  ///< the scene-description camera to render with
    Vec3d eye() const { return eye_; }
    Vec3d target() const { return eye_ + forward() * distance_; }
    Vec3d forward() const;
    Vec3d right() const;
    Vec3d up() const;
    double distance() const { return distance_; }

    double vfov_deg = 45.0;
    double fstop = 0.0;           ///< 0 = pinhole
    double focus_distance = 0.0;  ///< 0 = the orbit distance
    double fly_speed = 1.0;       ///< scene units per second (Shift: x5)
    double orbit_sensitivity = 0.005;  ///< radians per pixel

private:
    Vec3d eye_{0, 0, 5};
    double yaw_ = 0.0;    ///< radians; 0 looks along -Z
    double pitch_ = 0.0;  ///< radians, up positive
    double distance_ = 5.0;
    Vec3d velocity_{0.0};
};

}  // namespace ptcr::ui
