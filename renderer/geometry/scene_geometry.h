#pragma once
// The baked scene's geometry in two levels, and its ray queries.
//
// Small mesh objects are copied into one world-space "flat" geometry together with the quads
// and boxes (instance 0 when present), so that a scene of many small parts (a glTF assembly)
// is one BVH without overlapping instance boxes and without transforming rays: mesh objects of
// at most kFlattenObjectTriangles join it smallest first while the flat geometry stays within
// `flatten_triangles` triangles. (A large object gains nothing from it, its instance box
// rarely overlaps much, and moving it would rebuild a large BVH.)
// Every other mesh object is an instance: a transform and a material over the mesh's own
// geometry (renderer/geometry/mesh_geometry.h: object-space triangles, shading attributes and a
// wide BVH), shared by all objects that use the mesh. A top-level wide BVH holds the instances
// and the analytic spheres. Which objects are flat depends on the document only, so a bake
// with `reuse` gives the same hits as a fresh one. Baking with `reuse` (the previous bake of
// the same document) keeps every mesh geometry whose MeshDesc is unchanged (CowList identity)
// and the flat geometry when none of its pieces changed: moving an instanced object rebuilds
// only the top level, whatever the size of its mesh; moving a flat one rebuilds the flat
// geometry (bounded by the budget: about 0.1 s at the default).
//
// Primitive ids: triangles over all instances first (global ids 0..triangle_count()-1, in
// instance order), then the spheres.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"
#include "renderer/geometry/mesh_geometry.h"
#include "renderer/geometry/sphere.h"
#include "renderer/geometry/wide_bvh.h"
#include "renderer/scene/effects.h"

namespace ptcr {

struct PrimInfo {
    int32_t material = 0;
    int32_t light = -1;   ///< index into the render scene's lights, or -1
    int32_t object = -1;  ///< index of the SceneDesc object it came from
};

/// Everything known about a ray's closest hit, in world space.
struct SurfaceInteraction {
    SurfacePoint sp;   ///< point, error bound, geometric normal (as authored, not flipped)
    Vec3 ns{0.0f};     ///< interpolated shading normal (not normal-mapped)
    Vec2 uv{0.0f};
    Vec2 uv1{0.0f};
    Vec4 tangent{0.0f};  ///< xyz world tangent along +u, w handedness; zero when unknown
    Vec4 color{1.0f};    ///< vertex colour (linear RGBA)
    float t = 0.0f;
    uint32_t prim = 0;
    PrimInfo info;      ///< material, light and object of the primitive hit
};

/// Render-scene material index of a SceneDesc material id: scene materials follow the default
/// grey at index 0, and an id out of range falls back to it.
inline int32_t render_material_index(const SceneDesc& desc, MaterialId id) {
    return (id >= 0 && static_cast<size_t>(id) < desc.materials.size()) ? id + 1 : 0;
}

class SceneGeometry {
public:
    /// Bakes the visible objects of `desc`: spheres stay analytic, quads, boxes and small
    /// meshes (up to `flatten_triangles` in all; 0: none) join the flat geometry, other meshes
    /// become instances; so does object `keep_instanced` (the viewer's selection, which the
    /// user may be dragging: moving it then rebuilds only the top level). Objects with non-finite or degenerate transforms or bad mesh indices
    /// are skipped with a warning in `diag`. Adds the Spheres and ShadingNormals effects when
    /// present. `reuse`: the geometry of an earlier bake. Positions are baked in render space,
    /// `world - render_origin` (renderer/scene/render_origin.h), computed in double.
    static SceneGeometry bake(const SceneDesc& desc, const SceneGeometry* reuse, const FileLoc& loc,
                              Diagnostics& diag, EffectSet& effects, size_t flatten_triangles = kDefaultFlattenTriangles,
                              int32_t keep_instanced = -1, const Vec3d& render_origin = Vec3d(0.0));
    /// Default budget of the flat geometry: its rebuild after moving a flat object takes about
    /// 0.1 s on two cores.
    static constexpr size_t kDefaultFlattenTriangles = size_t(1) << 18;
    /// Mesh objects above this many triangles stay instances.
    static constexpr size_t kFlattenObjectTriangles = size_t(1) << 15;

    /// Light ids per primitive, from the light list built over this geometry (bake only):
    /// `light_of_tri` per instance (empty: no light in it), `sphere_light` per sphere.
    void assign_lights(std::vector<std::vector<int32_t>> light_of_tri, std::vector<int32_t> sphere_light);
    /// false: brute-force every primitive; `scalar`: the wide BVH's scalar path.
    void set_traversal(bool use_bvh, bool scalar) {
        use_bvh_ = use_bvh;
        scalar_traversal_ = scalar;
    }

    /// Closest hit over t in (0, t_max).
    std::optional<SurfaceInteraction> intersect(const Ray& ray, float t_max) const;
    /// True if anything is hit over t in (0, t_max).
    bool occluded(const Ray& ray, float t_max) const;
    /// Work a closest-hit query does: BVH nodes visited plus primitives tested (debug view).
    uint32_t traversal_cost(const Ray& ray) const;

    const Aabb& bounds() const { return bounds_; }
    size_t triangle_count() const { return ntri_; }
    size_t sphere_count() const { return spheres_.size(); }
    /// World-space vertices of triangle `prim` (global id < triangle_count()).
    TriangleVerts triangle(uint32_t prim) const;
    /// All triangles in world space, in global id order.
    std::vector<TriangleVerts> world_triangles() const;
    const SphereShape& sphere(size_t i) const { return spheres_[i]; }
    const std::vector<SphereShape>& spheres() const { return spheres_; }
    const std::vector<PrimInfo>& sphere_info() const { return sphere_info_; }
    const std::vector<Instance>& instances() const { return instances_; }
    const WideBvh& top_level() const { return top_; }

    /// Seconds spent building BVHs in this bake (only what was not reused), and how many mesh
    /// geometries it built, reused or refit (of those built, the ones whose vertices only moved).
    double bvh_build_seconds() const { return bvh_build_seconds_; }
    size_t geometries_built() const { return geometries_built_; }
    size_t geometries_reused() const { return geometries_reused_; }
    size_t geometries_refit() const { return geometries_refit_; }
    /// Bytes of geometry and BVHs (shared geometries counted once).
    size_t bytes() const;
    struct BvhSummary {
        size_t instances = 0, geometries = 0;  ///< geometries: distinct (shared counted once)
        size_t nodes = 0;      ///< wide nodes over the top level and every distinct geometry
        size_t top_nodes = 0;  ///< wide nodes of the top level
    };
    BvhSummary bvh_summary() const;

private:
    struct HitCtx;
    static float top_test(void* ctx, uint32_t entry, const Ray& ray, float t_max);
    /// Index of the instance that holds global triangle `prim`.
    size_t instance_of(uint32_t prim) const;
    SurfaceInteraction make_interaction(const HitCtx& h, float t) const;
    // Bake steps (scene_geometry_bake.cpp).
    void bake_flat(const std::vector<FlatPieceKey>& keys, const SceneGeometry* reuse, const FileLoc& loc,
                   Diagnostics& diag);
    void bake_instances(const SceneDesc& desc, const std::vector<size_t>& mesh_objects, const SceneGeometry* reuse,
                        const FileLoc& loc, Diagnostics& diag, const Vec3d& render_origin);
    void build_top_level();

    std::vector<Instance> instances_;
    std::vector<uint32_t> instance_prim_base_;  ///< sorted: first global id of each instance
    uint32_t ntri_ = 0;
    std::vector<SphereShape> spheres_;
    std::vector<PrimInfo> sphere_info_;
    WideBvh top_;
    Aabb bounds_;
    bool use_bvh_ = true;
    bool scalar_traversal_ = false;
    double bvh_build_seconds_ = 0.0;
    size_t geometries_built_ = 0, geometries_reused_ = 0, geometries_refit_ = 0;
};

}  // namespace ptcr
