#pragma once
// Axis-aligned bounding boxes and a conservative ray-box test.
#include <algorithm>

#include "engine/math.h"
#include "renderer/geometry/float_util.h"

namespace ptcr {

struct Aabb {
    Vec3 lo{kInfinity};
    Vec3 hi{-kInfinity};

    void grow(const Vec3& p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    void grow(const Aabb& b) { lo = glm::min(lo, b.lo); hi = glm::max(hi, b.hi); }
    bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    Vec3 extent() const { return empty() ? Vec3(0.0f) : hi - lo; }
    Vec3 center() const { return 0.5f * (lo + hi); }
    float area() const {
        Vec3 e = extent();
        return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
    }
    int longest_axis() const {
        Vec3 e = extent();
        return (e.x >= e.y && e.x >= e.z) ? 0 : (e.y >= e.z ? 1 : 2);
    }
};

/// Slab test over [0, t_max]. `inv_d` = 1 / ray direction (infinities allowed). The far
/// distance is widened by 2 gamma(3) so that rounding never misses a box the ray touches.
inline bool intersect_aabb(const Aabb& b, const Vec3& o, const Vec3& inv_d, float t_max,
                           float* t_enter) {
    float t0 = 0.0f, t1 = t_max;
    for (int a = 0; a < 3; ++a) {
        float tn = (b.lo[a] - o[a]) * inv_d[a];
        float tf = (b.hi[a] - o[a]) * inv_d[a];
        if (tn > tf) std::swap(tn, tf);
        tf *= 1.0f + 2.0f * gamma_bound(3);
        // Written so that a NaN (0 * inf when the origin lies on a slab) keeps the interval.
        t0 = tn > t0 ? tn : t0;
        t1 = tf < t1 ? tf : t1;
        if (t0 > t1) return false;
    }
    *t_enter = t0;
    return true;
}

}  // namespace ptcr
