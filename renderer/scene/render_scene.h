#pragma once
// The baked, read-only render scene: geometry in two levels, materials, lights and the camera
// set. Built from a SceneDesc; shared between threads.
//
// Two levels. Every mesh object is an instance: a transform and a material over the mesh's own
// geometry (renderer/geometry/mesh_geometry.h: object-space triangles, shading attributes and a wide
// BVH), shared by all objects that use the mesh. Quads and boxes are flattened into one
// world-space "static" geometry. A top-level wide BVH holds the instances and the analytic
// spheres. Baking with `reuse` (the previous bake of the same document) keeps every mesh
// geometry whose MeshDesc is unchanged (CowList identity), the static geometry when no quad
// or box changed, the textures and the baked sky: moving an object rebuilds only the top
// level and the light list, whatever the size of its mesh.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"
#include "renderer/geometry/bvh.h"
#include "renderer/scene/effects.h"
#include "renderer/lights/lights.h"
#include "renderer/geometry/mesh_geometry.h"
#include "renderer/materials/material.h"
#include "renderer/lights/scene_lighting.h"
#include "renderer/media/medium.h"
#include "renderer/geometry/sphere.h"
#include "renderer/materials/texture.h"
#include "renderer/geometry/wide_bvh.h"

namespace ptcr {

struct PrimInfo {
    int32_t material = 0;
    int32_t light = -1;   ///< index into lights, or -1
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

/// The material evaluated at a surface point: textures applied, normal map resolved.
struct MaterialPoint {
    BsdfVariant bsdf{DiffuseBsdf{Vec3(0.8f)}};
    Vec3 ns{0.0f, 0.0f, 1.0f};  ///< shading normal after normal mapping
    Vec3 emission{0.0f};        ///< front-side emitted radiance
    float alpha = 1.0f;         ///< coverage in [0,1] (1 for opaque materials)
    bool unlit = false;         ///< emits its base colour, scatters nothing
    bool two_sided = true;      ///< shade both sides (false: volumetric, keeps outward normal)
};

/// Options that change how a scene is baked (not what it contains).
struct BakeOptions {
    std::optional<Vec3> background_override;  ///< replaces the scene's background
    bool use_bvh = true;  ///< false: brute-force every primitive (to show what the BVH buys)
    bool scalar_traversal = false;  ///< force the scalar path of the wide BVH (tests, benchmarks)
    LightSelection light_selection = LightSelection::Tree;  ///< how NEE chooses a light
};

class RenderScene {
public:
    /// Bakes `desc`. Problems (bad indices, non-finite data) go to `diag`; offending pieces are
    /// skipped. Never throws.
    /// `reuse`: an earlier bake (of an earlier version of the same scene) whose unchanged parts
    /// are shared instead of rebuilt; results are identical to a bake without it.
    static std::shared_ptr<const RenderScene> bake(const SceneDesc& desc, const BakeOptions& opt,
                                                   Diagnostics& diag, const RenderScene* reuse = nullptr);

    /// Closest hit over t in (0, t_max).
    std::optional<SurfaceInteraction> intersect(const Ray& ray, float t_max = kInfinity) const;
    /// True if anything is hit over t in (0, t_max).
    bool occluded(const Ray& ray, float t_max) const;
    /// Work a closest-hit query does: BVH nodes visited plus primitives tested (debug view).
    uint32_t traversal_cost(const Ray& ray) const;

    const Material& material(int32_t id) const { return materials_[static_cast<size_t>(id)]; }
    /// Evaluates the hit's material: textures, vertex colour, normal map, alpha.
    MaterialPoint eval_material(const SurfaceInteraction& si) const;
    /// Coverage of the surface at a hit (alpha mask / blend), without building a BSDF.
    float eval_alpha(const SurfaceInteraction& si) const;
    const TextureStore& textures() const { return *textures_; }
    const std::vector<Light>& lights() const { return lights_; }
    const LightSampler& light_sampler() const { return light_sampler_; }
    /// Constant background radiance (black when the background is a map or sky).
    const Vec3& background() const { return lighting_.background; }
    /// Background, sun and punctual lights.
    const SceneLighting& lighting() const { return lighting_; }
    /// Participating media (fog and interiors); Material::interior_medium indexes them.
    const HomogeneousMedium& medium(int32_t id) const { return media_.media[static_cast<size_t>(id)]; }
    /// The medium outside closed objects (global fog), or -1 for vacuum.
    int32_t fog_medium() const { return media_.fog; }
    /// True when some ray segment may travel through a medium (the integrator tracks media).
    bool has_media() const { return !media_.media.empty(); }
    /// True when some material is an index-matched medium boundary (Material::index_matched).
    bool has_index_matched() const { return media_.index_matched; }
    const EffectSet& effects() const { return effects_; }
    const Aabb& bounds() const { return bounds_; }
    /// Triangles over all instances (global primitive ids 0..triangle_count()-1), then spheres.
    size_t triangle_count() const { return ntri_; }
    size_t sphere_count() const { return spheres_.size(); }
    /// World-space vertices of triangle `prim` (global id < triangle_count()).
    TriangleVerts triangle(uint32_t prim) const;
    /// All triangles in world space, in global id order (benchmarks, other backends).
    std::vector<TriangleVerts> world_triangles() const;
    /// World-space vertices of emissive triangle `i` (Light::index of a triangle light).
    const TriangleVerts& emitter_triangle(uint32_t i) const { return emitter_tris_[i]; }
    const SphereShape& sphere(size_t i) const { return spheres_[i]; }
    /// Instances of the top level (the static geometry, when present, is instance 0).
    const std::vector<Instance>& instances() const { return instances_; }
    /// The top-level BVH over instances and spheres.
    const WideBvh& top_level() const { return top_; }
    /// Seconds spent building BVHs in this bake (only what was not reused).
    double bvh_build_seconds() const { return bvh_build_seconds_; }
    /// Seconds the whole bake took, and how many mesh geometries it built or reused.
    double bake_seconds() const { return bake_seconds_; }
    size_t geometries_built() const { return geometries_built_; }
    size_t geometries_reused() const { return geometries_reused_; }
    /// Of the geometries built, how many refit an earlier BVH (only vertices had moved).
    size_t geometries_refit() const { return geometries_refit_; }
    /// Bytes of geometry and BVHs (shared geometries counted once).
    size_t geometry_bytes() const;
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

    std::vector<Instance> instances_;
    std::vector<uint32_t> instance_prim_base_;  ///< sorted: first global id of each instance
    uint32_t ntri_ = 0;
    std::vector<SphereShape> spheres_;
    std::vector<PrimInfo> sphere_info_;
    std::vector<TriangleVerts> emitter_tris_;  ///< world space, indexed by Light::index
    std::shared_ptr<const TextureStore> textures_;
    std::vector<Material> materials_;
    std::vector<Light> lights_;
    LightSampler light_sampler_;
    MediaSet media_;
    WideBvh top_;
    bool use_bvh_ = true;
    bool scalar_traversal_ = false;
    SceneLighting lighting_;
    EffectSet effects_;
    Aabb bounds_;
    double bvh_build_seconds_ = 0.0, bake_seconds_ = 0.0;
    // What the textures were baked from (reused by a later bake when unchanged).
    std::vector<std::shared_ptr<const Image>> texture_images_;
    std::vector<TextureDesc> texture_descs_;
    Diagnostics texture_diag_;
    size_t geometries_built_ = 0, geometries_reused_ = 0, geometries_refit_ = 0;
};

}  // namespace ptcr
