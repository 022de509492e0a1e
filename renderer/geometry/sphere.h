#pragma once
// Analytic spheres under any affine transform: the unit sphere in object space.
#include <optional>

#include "engine/math.h"
#include "renderer/geometry/aabb.h"
#include "renderer/geometry/ray.h"

namespace ptcr {

struct SphereShape {
    Mat4d world_from_object{1.0};
    Mat4d object_from_world{1.0};
    Mat3d normal_matrix{1.0};  ///< inverse transpose of the linear part
    double area_jacobian_det = 1.0;  ///< |det| of the linear part
    /// For similarity transforms (rotation, uniform scale, translation) the world-space sphere
    /// is round: centre and radius allow cone sampling of its solid angle.
    bool is_round = true;
    Vec3d center{0.0};
    double radius = 1.0;

    static SphereShape from_transform(const Mat4d& world_from_object);
    Aabb bounds() const;
    double surface_area() const;
};

struct SphereHit {
    float t;
    Vec3d p_object;  ///< on the unit sphere
};

/// Intersects over t in (0, t_max) (t in the units of ray.d). Computed in double precision.
std::optional<SphereHit> intersect_sphere(const SphereShape& s, const Ray& ray, float t_max);

/// World-space point, error bound and geometric normal (outward) of an object-space point on
/// the unit sphere.
SurfacePoint sphere_point(const SphereShape& s, const Vec3d& p_object);
/// Texture coordinates of an object-space point on the unit sphere.
Vec2 sphere_uv(const Vec3d& p_object);

}  // namespace ptcr
