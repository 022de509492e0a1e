#pragma once
// Geometry for interactive editing: world bounds of objects, the camera's projection (the same
// convention as renderer/integrator/camera.cpp), dragging in the view plane, framing, and new primitives
// placed in front of the camera. GL-free.
//
// NDC convention: x in [-1, 1] from the left to the right edge of the image, y in [-1, 1] from
// the bottom to the top edge. From pixels (0,0 = top-left): ndc = (2 px / w - 1, 1 - 2 py / h).
#include <optional>
#include <string>

#include "engine/math.h"
#include "engine/scene_desc.h"

namespace ptcr {

struct Aabb3d {
    Vec3d lo{std::numeric_limits<double>::infinity()};
    Vec3d hi{-std::numeric_limits<double>::infinity()};

    void grow(const Vec3d& p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    void grow(const Aabb3d& b) { lo = glm::min(lo, b.lo); hi = glm::max(hi, b.hi); }
    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    Vec3d center() const { return 0.5 * (lo + hi); }
    Vec3d extent() const { return empty() ? Vec3d(0.0) : hi - lo; }
    /// Corner i in 0..7: bit 0 selects x, bit 1 y, bit 2 z (0 = lo, 1 = hi).
    Vec3d corner(int i) const { return {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z}; }
};

/// World-space bounds of object `object` (mesh vertices, unit sphere, quad or box under its
/// transform; exact for all four). Empty for an out-of-range object or a missing mesh.
Aabb3d object_world_bounds(const SceneDesc& scene, int object);
/// Union of the bounds of all (visible, when `visible_only`) objects.
Aabb3d scene_world_bounds(const SceneDesc& scene, bool visible_only = true);

/// The camera's orthonormal frame and projection, as renderer/integrator/camera.cpp builds it.
struct ViewBasis {
    Vec3d origin{0.0}, right{1, 0, 0}, up{0, 1, 0}, forward{0, 0, -1};
    double tan_half_v = 0.414;  ///< perspective: tan(vfov / 2)
    double aspect = 1.0;        ///< width / height
    bool orthographic = false;
    double ortho_half_height = 1.0;
};
/// `aspect` <= 0 uses cam.aspect, or 1 when that is unset too.
ViewBasis view_basis(const CameraDesc& cam, double aspect);

/// Projects `p`: NDC in xy, depth along the view direction in z (z <= 0: behind the camera,
/// xy are then meaningless).
Vec3d project(const ViewBasis& v, const Vec3d& p);
/// The primary ray (pinhole) through NDC position `ndc`; direction not normalized.
struct ViewRay {
    Vec3d origin, direction;
};
ViewRay ndc_ray(const ViewBasis& v, Vec2 ndc);

/// Moves an object so that `pivot` follows the mouse from `ndc_from` to `ndc_to` on the plane
/// through `pivot` perpendicular to the view direction: the pivot's depth is unchanged and its
/// projection moves by exactly ndc_to - ndc_from. Returns `transform` unchanged when the
/// pivot is behind the camera or a ray misses the plane.
Mat4d drag_in_view_plane(const Mat4d& transform, const CameraDesc& cam, double aspect,
                         Vec2 ndc_from, Vec2 ndc_to, Vec3d pivot);

/// A camera with the same view direction, up and lens looking at the centre of `bounds` from
/// far enough that all of `bounds` is in view at `aspect` (orthographic: ortho_height fits it).
/// Returns `cam` unchanged for empty or non-finite bounds.
CameraDesc frame_bounds(const CameraDesc& cam, const Aabb3d& bounds, double aspect);

/// World from local for a light or camera at `position` whose -Z axis points along
/// `direction` (need not be normalized; a zero direction points down -Y), +Y as close to world
/// up as possible.
Mat4d look_transform(const Vec3d& position, const Vec3d& direction);
/// The -Z axis of `m`, normalized (a light's direction).
Vec3d forward_axis(const Mat4d& m);

/// New primitives centred on the view axis at the camera's focus (target) distance, sized to
/// about a fifth of the view height there. `material` is left -1 (the caller assigns one).
ObjectDesc make_sphere_object(const CameraDesc& cam, double aspect, std::string name = "Sphere");
ObjectDesc make_box_object(const CameraDesc& cam, double aspect, std::string name = "Box");
/// The quad faces the camera (its +Y normal points back along the view direction).
ObjectDesc make_quad_object(const CameraDesc& cam, double aspect, std::string name = "Quad");

}  // namespace ptcr
