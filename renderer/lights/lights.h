#pragma once
// Emitters and their sampling. Emissive triangles and spheres are area lights
// (renderer/lights/area_lights.h); the sun, environment (map or sky) and punctual lights
// (renderer/lights/scene_lighting.h) join them in one list, from which one LightSampler
// chooses. By default (LightSelection::Tree) it picks the distant lights by power with a fixed
// probability and the bounded ones with a light tree (renderer/lights/light_tree.h) that
// favours lights near and facing the reference point; LightSelection::Power picks every light
// by power alone (docs/lights.md). Scenes with more than 65,536 lights use Power, since the
// tree takes seconds to build for them (RenderScene::bake).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "engine/math.h"
#include "renderer/lights/light_strategy.h"
#include "renderer/lights/light_tree.h"
#include "renderer/lights/punctual.h"
#include "renderer/geometry/mesh_geometry.h"
#include "renderer/geometry/ray.h"
#include "renderer/geometry/sphere.h"
#include "renderer/sampling/sampling.h"

namespace ptcr {

class RenderScene;

enum class LightKind : uint8_t {
    Triangle, Sphere,           ///< area lights
    Punctual,                   ///< point, spot or directional (delta); index into punctual()
    Sun,                        ///< the sun disk (or a delta when its size is 0)
    Environment,                ///< the environment map or baked sky
};

struct Light {
    LightKind kind = LightKind::Triangle;
    uint32_t index = 0;  ///< triangle or sphere index in the render scene
    uint32_t prim = 0;   ///< primitive id in the render scene
    Vec3 emission{0.0f};
    bool two_sided = false;
    bool cosine = false;  ///< radiance scales with |cos| to the normal
    double area = 0.0;
    double flux = 0.0;    ///< non-area lights: the power estimate used for selection
    /// An emissive texture: `emission` is then its average over the light (for selection) and
    /// the radiance at a point is the material's emission times the texture there
    /// (RenderScene::emitter_radiance); `material` and `uv` (into AreaLights::uvs) say how.
    bool textured = false;
    int32_t material = -1;
    uint32_t uv = 0;
    double power() const;
    bool is_area() const { return kind == LightKind::Triangle || kind == LightKind::Sphere; }
};

/// A light sample as seen from a reference point.
struct LightSample {
    Vec3 le;            ///< emitted radiance towards the reference point
    Vec3 wi;            ///< unit direction from the reference point to the light point
    float pdf;          ///< solid-angle density, including the probability of choosing the light
    SurfacePoint point; ///< the point on the light (for the shadow ray)
    bool delta = false; ///< a delta light: pdf is the selection probability, no MIS
};

/// How one light is chosen per shading point.
enum class LightSelection : uint8_t {
    Power,  ///< probability proportional to power, the same everywhere
    Tree,   ///< distant lights by power, bounded lights by a light tree (depends on the point)
};

/// The shapes that lights index (Light::index): world-space emissive triangles, the scene's
/// spheres and its punctual lights.
struct LightShapes {
    std::span<const TriangleVerts> triangles;
    std::span<const SphereShape> spheres;
    std::span<const PunctualLight> punctual;
};

/// Bounds of a light for the light tree; nothing for distant lights (sun, environment,
/// directional), which the tree leaves out.
std::optional<LightBounds> light_bounds(const Light& light, const LightShapes& shapes);

class LightSampler {
public:
    /// Builds over `lights`; the tree's bounds come from the shapes they index.
    void build(const std::vector<Light>& lights, const LightShapes& shapes, LightSelection selection);
    bool empty() const { return dist_.empty(); }
    LightSelection selection() const { return selection_; }
    /// A light chosen from the point `p`; nothing when no light can reach it.
    std::optional<LightChoice> sample(float u, const Vec3& p) const;
    /// Probability with which sample() picks `light` from `p`.
    float pmf(size_t light, const Vec3& p) const;
    /// Probability of a distant light (independent of the point); 0 for a bounded one.
    float distant_pmf(size_t light) const;
    const LightTree& tree() const { return tree_; }

private:
    LightSelection selection_ = LightSelection::Power;
    Distribution1D dist_;           ///< Power: all lights. Tree: the distant lights only
    std::vector<int32_t> slot_;     ///< Tree: per light its index in distant_, -1 if bounded
    std::vector<uint32_t> distant_; ///< Tree: light ids of the distant lights
    float p_distant_ = 0.0f;        ///< Tree: probability of choosing a distant light
    LightTree tree_;
};

/// Radiance `le` of an emitter leaving a surface with geometric normal `ng` towards `w` (any
/// length): zero behind one-sided emitters, scaled by |cos| for cosine emitters.
Vec3 emission_toward(const Vec3& le, bool two_sided, bool cosine, const Vec3& ng, const Vec3& w);

/// Emitted radiance leaving the light's surface point with geometric normal `ng` towards `w`.
Vec3 light_emitted(const Light& light, const Vec3& ng, const Vec3& w);

/// Samples a point on one light (chosen by power) as seen from `ref`.
std::optional<LightSample> sample_light(const RenderScene& scene, const SurfacePoint& ref,
                                        float u_choose, Vec2 u);

/// Solid-angle density with which sample_light would have produced the light point `p_light`
/// (geometric normal `ng_light`) on light `light` from `ref_p`; includes the selection pmf.
float light_pdf(const RenderScene& scene, uint32_t light, const Vec3& ref_p, const Vec3& p_light,
                const Vec3& ng_light);

/// Solid-angle density (with the selection pmf) with which sample_light produces the unit
/// direction `w` from the environment and the sun together (0 for absent or delta lights).
float infinite_light_pdf(const RenderScene& scene, const Vec3& w);

/// Radiance arriving along a ray that escapes the scene in direction `d`: the constant
/// background, the environment and the sun. With `mis`, the environment and the sun are
/// weighted against light sampling for a direction drawn from a BSDF with solid-angle density
/// `bsdf_pdf` (power heuristic, or as `strategy` says); without it (camera rays, specular
/// bounces) they count fully.
Vec3 escaped_radiance(const RenderScene& scene, const Vec3& d, float bsdf_pdf, bool mis,
                      LightStrategy strategy = LightStrategy::Mis);

}  // namespace ptcr
