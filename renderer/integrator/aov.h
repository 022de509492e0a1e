#pragma once
// Auxiliary outputs (AOVs) and debug views: what the camera sees first, not how it is lit.
// The film accumulates the denoiser's guides from the path tracer's own camera paths
// (PathIntegrator::li records an AovSample per sample); render_aovs renders the same images in a
// pass of their own, for tests that check the two agree. Debug views replace the beauty image
// in the viewer and the CLI (`--debug-view`).
#include <cstdint>
#include <vector>

#include "renderer/integrator/camera.h"
#include "renderer/integrator/integrator.h"

namespace ptcr {

class RenderScene;
struct MaterialPoint;

/// The albedo a denoiser guide shows for a shading point: the base colour (0 when unlit).
Vec3 bsdf_albedo(const MaterialPoint& mp);

/// The first non-specular surface along a camera ray. Smooth mirrors and glass (delta BSDFs)
/// are followed, up to 8 of them, so a mirror shows the albedo of what it reflects, as
/// denoisers expect; alpha-transparent surfaces are crossed stochastically.
struct AovSample {
    bool hit = false;
    Vec3 albedo{0.0f};    ///< base colour (unlit and missed rays: 0)
    Vec3 normal{0.0f};    ///< shading normal after normal mapping, facing the ray
    float depth = 0.0f;   ///< distance along the camera ray to the first hit (0 when missed)
    Vec3 position{0.0f};  ///< world position of the first hit
};

AovSample first_surface(const RenderScene& scene, const Ray& camera_ray, Sampler& sampler);

/// The colour of a debug view (anything but Beauty and Bounce) along a camera ray.
/// `pixel_spread` is the angle one pixel subtends (radians), for the wireframe's line width.
Vec3 debug_view_color(const RenderScene& scene, DebugView view, const Ray& camera_ray,
                      Sampler& sampler, float pixel_spread);

/// True for the views debug_view_color draws (the others are path traced).
inline bool is_surface_debug_view(DebugView v) { return v != DebugView::Beauty && v != DebugView::Bounce; }

/// AOV images averaged over `spp` jittered samples per pixel (rows top to bottom).
struct AovImages {
    int width = 0, height = 0;
    std::vector<float> albedo;    ///< RGB
    std::vector<float> normal;    ///< XYZ, averaged (not renormalized)
    std::vector<float> depth;     ///< one value; 0 where nothing was hit
    std::vector<float> position;  ///< XYZ
    std::vector<float> coverage;  ///< fraction of samples that hit a surface
};

AovImages render_aovs(const RenderScene& scene, const Camera& camera, int spp, uint64_t seed = 0,
                      int threads = 0);

/// A heat-map colour for t in [0, 1]: black, blue, green, yellow, red, white.
Vec3 heat_map(float t);

}  // namespace ptcr
