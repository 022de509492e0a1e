#include "renderer/scene/render_origin.h"

#include "renderer/geometry/rebase.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ptcr {

namespace {
double max_abs(const Vec3d& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

void grow_box(WorldBounds& b, const Mat4d& m, const Vec3d& lo, const Vec3d& hi) {
    for (int c = 0; c < 8; ++c) {
        const Vec3d p((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
        const Vec3d w = transform_point(m, p);
        if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z)) continue;
        b.lo = glm::min(b.lo, w);
        b.hi = glm::max(b.hi, w);
    }
}
}  // namespace

WorldBounds scene_world_bounds(const SceneDesc& desc) {
    WorldBounds b;
    for (const ObjectDesc& o : desc.objects) {
        if (!o.visible) continue;
        if (o.shape != ShapeKind::Mesh) {
            grow_box(b, o.transform, Vec3d(-1.0), Vec3d(1.0));
            continue;
        }
        if (o.mesh < 0 || static_cast<size_t>(o.mesh) >= desc.meshes.size()) continue;
        const MeshDesc& m = desc.meshes[static_cast<size_t>(o.mesh)];
        Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (const Vec3& p : m.positions) {
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        if (lo.x <= hi.x) grow_box(b, o.transform, Vec3d(lo), Vec3d(hi));
    }
    return b;
}

Vec3d choose_render_origin(const SceneDesc& desc, const Vec3d* previous) {
    const WorldBounds b = scene_world_bounds(desc);
    if (b.empty()) return previous ? *previous : Vec3d(0.0);
    const Vec3d centre = 0.5 * (b.lo + b.hi);
    const double half = std::max(0.5 * max_abs(b.hi - b.lo), 1e-300);
    if (previous && max_abs(centre - *previous) <= kRebaseRatio * half) return *previous;
    return rebase_point(b.lo, b.hi);
}

}  // namespace ptcr
