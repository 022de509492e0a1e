#pragma once
// The unidirectional path tracer: next-event estimation to emitters with multiple importance
// sampling (power heuristic), Russian roulette on throughput, a bounce limit.
#include <cstdint>

#include "engine/math.h"
#include "renderer/ray.h"
#include "renderer/sampler.h"

namespace ptcr {

class RenderScene;

struct IntegratorSettings {
    /// Light that reached the camera after at most this many scattering events is counted
    /// (0: emitters seen directly; 1: direct lighting; ...).
    int max_bounces = 16;
};

/// Per-thread counters, summed after a pass.
struct TraceCounters {
    uint64_t rays = 0;  ///< closest-hit and shadow rays
};

class PathIntegrator {
public:
    PathIntegrator(const RenderScene& scene, IntegratorSettings settings)
        : scene_(scene), settings_(settings) {}

    /// Radiance along the camera ray. The sampler is positioned after the camera dimensions.
    Vec3 li(const Ray& camera_ray, IndependentSampler& sampler, TraceCounters& counters) const;

    /// First sampler dimension used by li (the camera uses the ones before it).
    static constexpr uint32_t kFirstDimension = 4;

private:
    const RenderScene& scene_;
    IntegratorSettings settings_;
};

}  // namespace ptcr
