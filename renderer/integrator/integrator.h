#pragma once
// The unidirectional path tracer: next-event estimation to emitters with multiple importance
// sampling (power heuristic), Russian roulette on throughput after a few bounces, a bounce limit.
#include <cstdint>

#include "engine/math.h"
#include "engine/scene_desc.h"
#include "renderer/media/medium.h"
#include "renderer/lights/light_strategy.h"
#include "renderer/geometry/ray.h"
#include "renderer/sampling/sampler.h"

namespace ptcr {

class RenderScene;
struct AovSample;

/// What a pixel shows. Beauty is the path-traced image; the others are debug views.
enum class DebugView {
    Beauty,
    ShadingNormal,  ///< shading normal (after normal mapping) as 0.5 + 0.5 n
    Uv,             ///< TEXCOORD_0 as (fract u, fract v, 0)
    FrontBack,      ///< green where the camera sees the front face, red for the back
    Depth,          ///< distance along the camera ray, shaded 1 / (1 + t / scene radius)
    BvhCost,        ///< nodes + primitives visited by the camera ray, as a heat map
    Wireframe,      ///< triangle edges over the albedo
    Albedo,         ///< base colour at the first hit
    Bounce,         ///< only the light that arrives after exactly `debug_bounce` bounces
};

struct IntegratorSettings {
    /// Light that reached the camera after at most this many scattering events is counted
    /// (0: emitters seen directly; 1: direct lighting; ...).
    int max_bounces = 16;
    /// Russian roulette may end a path only after this many scattering events, with survival
    /// probability sqrt(max throughput) (Cycles' rule; Mitsuba also starts at 5): ending paths
    /// early under bright surroundings costs more variance than their time is worth. kNoRoulette:
    /// paths end only at max_bounces or zero throughput.
    int roulette_depth = 5;
    static constexpr int kNoRoulette = -1;
    SamplerKind sampler = SamplerKind::Sobol;
    /// How direct light is found (renderer/lights/light_strategy.h); all strategies are unbiased.
    LightStrategy light_strategy = LightStrategy::Mis;
    DebugView debug_view = DebugView::Beauty;
    int debug_bounce = 1;
    /// Firefly clamps (biased; 0 = off, the default): each contribution of light that arrived
    /// after exactly one scattering event (direct light) or after more (indirect) is scaled so
    /// that its largest channel is at most this. Light seen directly is never clamped.
    float clamp_direct = 0.0f;
    float clamp_indirect = 0.0f;
    /// Use the kernel that handles every effect even when the scene lacks some (to measure
    /// what specialization saves; bench/kernel_bench.cpp).
    bool all_effects_kernel = false;
    bool operator==(const IntegratorSettings&) const = default;
};

/// Per-thread counters, summed after a pass.
struct TraceCounters {
    uint64_t rays = 0;  ///< closest-hit and shadow rays
};

class PathIntegrator {
public:
    /// `camera_origin`: where camera rays start, to find the media the camera is inside
    /// (fog, or the interior of closed objects around it); null = only the global fog.
    PathIntegrator(const RenderScene& scene, IntegratorSettings settings,
                   const Vec3* camera_origin = nullptr);

    /// Radiance along the camera ray. The sampler is positioned after the camera dimensions.
    /// With `guide`, also what the path found first for the denoiser (AovSample's meaning:
    /// depth and position of the first hit, albedo and normal of the first non-specular one).
    Vec3 li(const Ray& camera_ray, Sampler& sampler, TraceCounters& counters, AovSample* guide = nullptr) const;

    /// First sampler dimension used by li (the camera uses the ones before it).
    static constexpr uint32_t kFirstDimension = 4;

private:
    /// The path tracer; kMedia adds medium tracking, free flights and NEE from medium points.
    /// Chosen once per integrator, so scenes without media pay nothing for them.
    template <bool kMedia>
    Vec3 li_impl(const Ray& camera_ray, Sampler& sampler, TraceCounters& counters, AovSample* guide) const;

    const RenderScene& scene_;
    IntegratorSettings settings_;
    bool media_ = false;  ///< the scene has participating media (fog, absorbing or scattering interiors)
    MediumStack camera_media_;
};

}  // namespace ptcr
