#pragma once
// Watertight ray-triangle intersection (Woop, Benthin and Wald 2013, as in pbrt-v4).
#include <optional>

#include "engine/math.h"
#include "renderer/geometry/ray.h"

namespace ptcr {

struct TriangleHit {
    float t;
    float b0, b1, b2;  ///< barycentrics of p0, p1, p2
};

/// Intersects `ray` with triangle (p0, p1, p2) over t in (0, t_max). Shared edges are never
/// missed (no cracks) and t is conservatively positive. Degenerate triangles never hit.
/// The error bound on t assumes |ray.d| is about 1 (it mixes world and t units): pass unit
/// directions, as RenderScene does, or short segments are rejected as self-intersections.
/// `conservative_t` = false accepts any t > 0 (for rays spawned off a triangle they skip).
std::optional<TriangleHit> intersect_triangle(const Ray& ray, float t_max, const Vec3& p0,
                                              const Vec3& p1, const Vec3& p2,
                                              bool conservative_t = true);

/// The hit point from barycentrics with its absolute error bound.
inline SurfacePoint triangle_point(const TriangleHit& h, const Vec3& p0, const Vec3& p1,
                                   const Vec3& p2) {
    SurfacePoint sp;
    sp.p = h.b0 * p0 + h.b1 * p1 + h.b2 * p2;
    Vec3 abs_sum = glm::abs(h.b0 * p0) + glm::abs(h.b1 * p1) + glm::abs(h.b2 * p2);
    sp.error = gamma_bound(7) * abs_sum;
    sp.ng = glm::normalize(glm::cross(p1 - p0, p2 - p0));
    return sp;
}

}  // namespace ptcr
