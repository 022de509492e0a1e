#pragma once
#include <utility>
// The baked, read-only render scene: a thin aggregate of the parts baked from a SceneDesc, each
// by its own function that owns its output, shared between threads:
//   textures      bake_textures            renderer/materials/texture.h
//   materials     bake_material            renderer/materials/material.h
//   media         bake_media               renderer/media/medium.h
//   geometry      SceneGeometry::bake      renderer/geometry/scene_geometry.h (two levels, queries)
//   area lights   collect_area_lights      renderer/lights/area_lights.h
//   lighting      bake_lighting            renderer/lights/scene_lighting.h (background, sun, punctual)
//   light choice  LightSampler::build      renderer/lights/lights.h
// Baking with `reuse` (the previous bake of the same document) shares every part that did not
// change: moving an object rebuilds only the top level and the light list, whatever the size of
// its mesh (docs/editing.md).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"
#include "renderer/scene/effects.h"
#include "renderer/lights/area_lights.h"
#include "renderer/lights/lights.h"
#include "renderer/geometry/scene_geometry.h"
#include "renderer/materials/material.h"
#include "renderer/lights/scene_lighting.h"
#include "renderer/media/medium.h"
#include "renderer/materials/texture.h"

namespace ptcr {

/// The material evaluated at a surface point: textures applied, normal map resolved.
struct MaterialPoint {
    BsdfVariant bsdf{DiffuseBsdf{Vec3(0.8f)}};
    Vec3 ns{0.0f, 0.0f, 1.0f};  ///< shading normal after normal mapping
    /// The clear coat's own shading normal (its normal map, or the unmapped normal when only
    /// the base is normal-mapped: KHR_materials_clearcoat); (0, 0, 0) = the same as `ns`.
    Vec3 coat_ns{0.0f};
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
    /// Mesh objects copied into the world-space flat geometry, smallest first, up to this many
    /// triangles in all (0: every mesh object is an instance; see scene_geometry.h).
    size_t flatten_triangles = SceneGeometry::kDefaultFlattenTriangles;
    /// Materials without sheen, clear coat and transmission shade with the base-lobes BSDF
    /// (false: every PBR material runs the full model, to measure what that costs).
    bool specialize_lobes = true;
    /// An object kept out of the flat geometry (-1: none): the viewer passes its selection, so
    /// that dragging it re-bakes only the top level (the first move takes it out once).
    int32_t keep_instanced = -1;
    /// Bake a scene far from the world origin around its centre (renderer/scene/render_origin.h);
    /// false keeps world coordinates, to test float robustness without it.
    bool rebase = true;
    /// Bytes the baked geometry may take (0: the memory available; engine/memory_budget.h):
    /// a scene estimated above it is refused with an error (and baked empty).
    uint64_t memory_budget = 0;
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
    std::optional<SurfaceInteraction> intersect(const Ray& ray, float t_max = kInfinity) const {
        return geometry_.intersect(ray, t_max);
    }
    /// True if anything is hit over t in (0, t_max).
    bool occluded(const Ray& ray, float t_max) const { return geometry_.occluded(ray, t_max); }
    /// Work a closest-hit query does: BVH nodes visited plus primitives tested (debug view).
    uint32_t traversal_cost(const Ray& ray) const { return geometry_.traversal_cost(ray); }

    const Material& material(int32_t id) const { return materials_[static_cast<size_t>(id)]; }
    /// Evaluates the hit's material: textures, vertex colour, normal map, alpha.
    MaterialPoint eval_material(const SurfaceInteraction& si) const;
    /// Coverage of the surface at a hit (alpha mask / blend), without building a BSDF.
    float eval_alpha(const SurfaceInteraction& si) const;
    const TextureStore& textures() const { return *textures_.store; }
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
    /// The two-level geometry (renderer/geometry/scene_geometry.h).
    const SceneGeometry& geometry() const { return geometry_; }
    const Aabb& bounds() const { return geometry_.bounds(); }  ///< in render space
    /// The geometry's bounds in world space (the render origin twice when there is none).
    std::pair<Vec3d, Vec3d> world_bounds() const {
        const Aabb& b = bounds();
        if (b.empty()) return {render_origin_, render_origin_};
        return {to_world(b.lo), to_world(b.hi)};
    }
    /// Triangles over all instances (global primitive ids 0..triangle_count()-1), then spheres.
    size_t triangle_count() const { return geometry_.triangle_count(); }
    size_t sphere_count() const { return geometry_.sphere_count(); }
    /// World-space vertices of triangle `prim` (global id < triangle_count()).
    TriangleVerts triangle(uint32_t prim) const { return geometry_.triangle(prim); }
    /// All triangles in world space, in global id order (benchmarks, other backends).
    std::vector<TriangleVerts> world_triangles() const { return geometry_.world_triangles(); }
    /// World-space vertices of emissive triangle `i` (Light::index of a triangle light).
    const TriangleVerts& emitter_triangle(uint32_t i) const { return emitter_tris_[i]; }
    /// The radiance a textured light `l` emits at UVs `uv_sets` (renderer/lights/area_lights.h).
    Vec3 textured_light_radiance(const Light& l, const Vec2 uv_sets[2]) const {
        return textured_emission(materials_[static_cast<size_t>(l.material)], *textures_.store, uv_sets);
    }
    /// A textured triangle light's corner UVs (AreaLights::uvs).
    const std::array<Vec2, 6>& emitter_uvs(const Light& l) const { return emitter_uvs_[l.uv]; }
    const SphereShape& sphere(size_t i) const { return geometry_.sphere(i); }
    /// Instances of the top level (the flat geometry, when present, is instance 0).
    const std::vector<Instance>& instances() const { return geometry_.instances(); }
    /// The top-level BVH over instances and spheres.
    const WideBvh& top_level() const { return geometry_.top_level(); }
    /// Seconds spent building BVHs in this bake (only what was not reused).
    double bvh_build_seconds() const { return geometry_.bvh_build_seconds(); }
    /// Seconds the whole bake took, and how many mesh geometries it built or reused.
    double bake_seconds() const { return bake_seconds_; }
    size_t geometries_built() const { return geometry_.geometries_built(); }
    size_t geometries_reused() const { return geometry_.geometries_reused(); }
    /// Of the geometries built, how many refit an earlier BVH (only vertices had moved).
    size_t geometries_refit() const { return geometry_.geometries_refit(); }
    /// Bytes of geometry and BVHs (shared geometries counted once).
    size_t geometry_bytes() const { return geometry_.bytes(); }
    using BvhSummary = SceneGeometry::BvhSummary;
    BvhSummary bvh_summary() const { return geometry_.bvh_summary(); }

    /// World position of render space's origin (renderer/scene/render_origin.h): every baked
    /// position is `world - render_origin()`; (0, 0, 0) for scenes near the world origin.
    const Vec3d& render_origin() const { return render_origin_; }
    Vec3 to_render(const Vec3d& world) const { return Vec3(world - render_origin_); }
    Vec3d to_world(const Vec3& render) const { return Vec3d(render) + render_origin_; }

private:
    Vec3d render_origin_{0.0};
    BakedTextures textures_;
    std::vector<Material> materials_;
    MediaSet media_;
    SceneGeometry geometry_;
    std::vector<Light> lights_;
    std::vector<TriangleVerts> emitter_tris_;  ///< world space, indexed by Light::index
    std::vector<std::array<Vec2, 6>> emitter_uvs_;  ///< textured triangle lights, by Light::uv
    LightSampler light_sampler_;
    SceneLighting lighting_;
    EffectSet effects_;
    double bake_seconds_ = 0.0;
    bool specialize_lobes_ = true;  ///< BakeOptions::specialize_lobes
};

}  // namespace ptcr
