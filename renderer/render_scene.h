#pragma once
// The baked, read-only render scene: world-space geometry, one BVH over all primitives,
// materials, lights and the camera set. Built once from a SceneDesc; shared between threads.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"
#include "renderer/bvh.h"
#include "renderer/effects.h"
#include "renderer/lights.h"
#include "renderer/material.h"
#include "renderer/scene_lighting.h"
#include "renderer/medium.h"
#include "renderer/sphere.h"
#include "renderer/texture.h"
#include "renderer/wide_bvh.h"

namespace ptcr {

struct TriangleVerts {
    Vec3 p0, p1, p2;
};

struct PrimInfo {
    int32_t material = 0;
    int32_t light = -1;   ///< index into lights, or -1
    int32_t object = -1;  ///< index of the SceneDesc object it came from
    uint32_t v[3] = {~0u, ~0u, ~0u};  ///< triangles: indices into shading arrays (~0u = none)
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
    const PrimInfo* info = nullptr;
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
    static std::shared_ptr<const RenderScene> bake(const SceneDesc& desc, const BakeOptions& opt,
                                                   Diagnostics& diag);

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
    const TextureStore& textures() const { return textures_; }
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
    const Bvh& bvh() const { return bvh_; }
    /// The 4-wide SIMD BVH that intersect() and occluded() traverse (collapsed from bvh()).
    const WideBvh& wide_bvh() const { return wide_; }
    size_t triangle_count() const { return tris_.size(); }
    size_t sphere_count() const { return spheres_.size(); }
    const TriangleVerts& triangle(size_t i) const { return tris_[i]; }
    const SphereShape& sphere(size_t i) const { return spheres_[i]; }
    const PrimInfo& prim_info(uint32_t prim) const { return info_[prim]; }
    double bvh_build_seconds() const { return bvh_build_seconds_; }

private:
    struct PrimHit {
        float t;
        uint32_t prim;
        float b1, b2;     // triangles
        Vec3d p_object;   // spheres
    };
    float intersect_prim(uint32_t prim, const Ray& ray, float t_max, PrimHit* hit) const;
    SurfaceInteraction make_interaction(const PrimHit& h, const Ray& ray) const;
    static float sphere_test(void* ctx, uint32_t prim, const Ray& ray, float t_max);

    std::vector<TriangleVerts> tris_;
    std::vector<SphereShape> spheres_;
    std::vector<PrimInfo> info_;  ///< triangles first, then spheres
    std::vector<Vec3> shading_normals_;  ///< per vertex, zero when the mesh has none
    std::vector<Vec2> shading_uvs_;
    std::vector<Vec2> shading_uvs1_;
    std::vector<Vec4> shading_tangents_;  ///< zero when the mesh has none
    std::vector<Vec4> shading_colors_;
    TextureStore textures_;
    std::vector<Material> materials_;
    std::vector<Light> lights_;
    LightSampler light_sampler_;
    MediaSet media_;
    Bvh bvh_;
    WideBvh wide_;
    bool use_bvh_ = true;
    bool scalar_traversal_ = false;
    SceneLighting lighting_;
    EffectSet effects_;
    Aabb bounds_;
    double bvh_build_seconds_ = 0.0;
};

}  // namespace ptcr
