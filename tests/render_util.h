#pragma once
// Rendering helpers shared by the tests that render whole images (include after Catch2).
#include <memory>

#include "renderer/scene/render_scene.h"
#include "renderer/session/render_session.h"
#include "test_util.h"

namespace ptcr::test {

/// Bakes `desc`, requiring no errors.
inline std::shared_ptr<const RenderScene> bake_clean(const SceneDesc& desc, const BakeOptions& bake = {}) {
    Diagnostics d;
    auto scene = RenderScene::bake(desc, bake, d);
    REQUIRE_FALSE(d.has_errors());
    return scene;
}

/// Renders `scene` through `cam` (rs.width x rs.height) to completion, requiring no invalid samples.
inline FilmSnapshot render_film(const std::shared_ptr<const RenderScene>& scene, const CameraDesc& cam,
                                const RenderSettings& rs) {
    RenderSession session(scene, Camera(cam, rs.width, rs.height), rs);
    session.run();
    REQUIRE(session.progress().invalid_samples == 0);
    return session.snapshot();
}

/// Bakes `desc` and renders its first camera at w x h and `spp` (independent sampler unless
/// given), requiring no errors and no invalid samples.
inline FilmSnapshot render(const SceneDesc& desc, int w, int h, uint64_t spp, int threads = 0,
                           BakeOptions bake = {}, uint64_t seed = 0, uint32_t max_pass = 64,
                           SamplerKind sampler = SamplerKind::Independent) {
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.spp = spp;
    rs.threads = threads;
    rs.seed = seed;
    rs.max_pass_spp = max_pass;
    rs.integrator.sampler = sampler;
    return render_film(bake_clean(desc, bake), desc.cameras.at(0), rs);
}

/// What two scenes must agree on for the same ray.
enum class SameHit {
    Exact,   ///< the same primitive at the same distance, of the same object
    Object,  ///< the same object (the floats of the two may differ)
};

/// Traces `n` rays with origins in [-9, 9]^3 and random directions (from `seed`) through both
/// scenes, requiring that both hit or both miss and that hits agree as `same` says. Returns how
/// many rays hit.
inline int require_same_hits(const RenderScene& a, const RenderScene& b, uint64_t seed, SameHit same,
                             int n = 2000) {
    Rng rr(seed);
    int hits = 0;
    for (int i = 0; i < n; ++i) {
        Ray r{rr.in_box(-9, 9), rr.unit_vector()};
        auto ha = a.intersect(r);
        auto hb = b.intersect(r);
        INFO("ray " << i);
        REQUIRE(ha.has_value() == hb.has_value());
        if (!ha) continue;
        ++hits;
        if (same == SameHit::Exact) {
            REQUIRE(ha->prim == hb->prim);
            REQUIRE(ha->t == hb->t);
        }
        REQUIRE(ha->info.object == hb->info.object);
    }
    return hits;
}

}  // namespace ptcr::test
