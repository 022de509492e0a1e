#pragma once
// The render-space origin (docs/robustness.md). Float positions have a resolution proportional
// to their distance from the origin: a 2-unit box 10^4 units away is resolved only to about
// 10^-3, so hit points round across the walls of its corners and light leaks in. A scene far
// from the world origin compared with its size is therefore baked relative to a point near its
// centre, chosen here: every baked position (geometry, camera, punctual lights) is
// `world - origin`, computed in double from the scene's double-precision transforms, so such a
// scene renders exactly as if it sat at the origin.
#include "engine/scene_desc.h"

namespace ptcr {

/// Axis-aligned bounds of the visible objects of `desc` in world space (empty: lo > hi).
struct WorldBounds {
    Vec3d lo{1e300}, hi{-1e300};
    bool empty() const { return lo.x > hi.x; }
};
WorldBounds scene_world_bounds(const SceneDesc& desc);

/// The origin to bake `desc` around: rebase_point of its bounds (renderer/geometry/rebase.h).
/// `previous` (an earlier bake's origin) is kept while it is as good, so that edits keep theirs.
Vec3d choose_render_origin(const SceneDesc& desc, const Vec3d* previous = nullptr);

}  // namespace ptcr
