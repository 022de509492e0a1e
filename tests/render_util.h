#pragma once
// Rendering helpers shared by the tests that render whole images (include after Catch2).
#include <memory>

#include "renderer/scene/render_scene.h"
#include "renderer/session/render_session.h"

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

}  // namespace ptcr::test
