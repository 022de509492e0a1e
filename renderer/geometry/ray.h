#pragma once
// Rays and the one place where secondary ray origins are chosen.
//
// Every intersection reports its hit point together with a conservative bound on the absolute
// floating-point error of that point (per axis). New rays leave from the point pushed along the
// geometric normal by just enough to clear that error box, then rounded away from the surface
// (pbrt-v4's approach). A ray leaving a triangle also never tests that triangle again (a plane
// cannot be re-entered); this lets hits on a neighbouring surface at tiny distances, as at the
// inside corner of a box, count as hits instead of being discarded as possible
// self-intersections. No fixed epsilon appears anywhere, so scenes at 1e-4 or 1e4 scale, or far
// from the origin, neither self-intersect nor leak; and rays have no maximum distance.
#include <cstdint>

#include "engine/math.h"
#include "renderer/geometry/float_util.h"

namespace ptcr {

inline constexpr uint32_t kNoPrim = ~0u;

struct Ray {
    Vec3 o{0.0f};
    Vec3 d{0.0f, 0.0f, 1.0f};  ///< not necessarily normalized
    uint32_t skip_prim = kNoPrim;  ///< a planar primitive the ray leaves and must not re-hit
    uint32_t skip_prim_end = kNoPrim;  ///< shadow rays: the planar primitive they end on
};

/// A surface point with its error bound: the true point lies in [p - error, p + error].
struct SurfacePoint {
    Vec3 p{0.0f};
    Vec3 error{0.0f};
    Vec3 ng{0.0f, 0.0f, 1.0f};  ///< geometric normal (unit length)
    uint32_t planar_prim = kNoPrim;  ///< the triangle the point lies on, if it is one
};

/// The origin for a ray leaving `sp` in direction `w`: outside the point's error box, on the
/// side of the surface that `w` points to.
inline Vec3 offset_ray_origin(const SurfacePoint& sp, const Vec3& w) {
    const Vec3& n = sp.ng;
    float d = glm::dot(glm::abs(n), sp.error);
    Vec3 offset = d * n;
    if (glm::dot(w, n) < 0.0f) offset = -offset;
    Vec3 po = sp.p + offset;
    for (int i = 0; i < 3; ++i) {
        if (offset[i] > 0) po[i] = next_float_up(po[i]);
        else if (offset[i] < 0) po[i] = next_float_down(po[i]);
    }
    return po;
}

/// A ray leaving `sp` in direction `w`; intersect it over t in (0, infinity).
inline Ray spawn_ray(const SurfacePoint& sp, const Vec3& w) {
    return {offset_ray_origin(sp, w), w, sp.planar_prim};
}

/// A segment from `from` to the surface point `to`, both ends offset off their surfaces. Test
/// occlusion over t in (0, 1): d is the full (unnormalized) segment, so t = 1 is the far end.
inline Ray spawn_ray_to(const SurfacePoint& from, const SurfacePoint& to) {
    Vec3 pf = offset_ray_origin(from, to.p - from.p);
    Vec3 pt = offset_ray_origin(to, pf - to.p);
    // The target's own triangle cannot block a segment ending on it; testing it anyway would
    // let rounding of t near 1 wrongly occlude the light.
    return {pf, pt - pf, from.planar_prim, to.planar_prim};
}

/// A segment from `from` towards a point `to` that lies on no surface (e.g. a point light).
inline Ray spawn_ray_to_point(const SurfacePoint& from, const Vec3& to) {
    Vec3 pf = offset_ray_origin(from, to - from.p);
    return {pf, to - pf, from.planar_prim};
}

}  // namespace ptcr
