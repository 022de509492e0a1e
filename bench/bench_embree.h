#pragma once
// Intel Embree 3 over a RenderScene's triangles (and its spheres, as user geometry calling our
// sphere test), for `ptcr bench`. Without PTCR_HAVE_EMBREE, create() returns nothing.
#include <cstdint>
#include <memory>

#include "renderer/scene/render_scene.h"

namespace ptcr::bench {

class EmbreeScene {
public:
    static bool available();
    /// Builds the scene (rtcCommitScene with `threads` build threads); null without Embree.
    static std::unique_ptr<EmbreeScene> create(const RenderScene& scene, int threads);
    virtual ~EmbreeScene() = default;
    /// Closest hit over (0, t_max): t (>= t_max on a miss) and our primitive index.
    virtual float intersect(const Ray& ray, float t_max, uint32_t* prim) const = 0;
    virtual bool occluded(const Ray& ray, float t_max) const = 0;
    virtual double build_ms() const = 0;
    virtual size_t bytes() const = 0;  ///< memory Embree reported for the scene
};

}  // namespace ptcr::bench
