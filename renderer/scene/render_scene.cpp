#include "renderer/scene/render_scene.h"

#include <algorithm>
#include <chrono>
#include <unordered_set>

#include "renderer/lights/area_lights.h"
#include "engine/memory_budget.h"
#include "renderer/scene/render_origin.h"

namespace ptcr {

namespace {
using Clock = std::chrono::steady_clock;

std::vector<Material> bake_materials(const SceneDesc& desc, size_t n_textures, const FileLoc& loc,
                                     Diagnostics& diag, EffectSet& effects) {
    // Index 0 is the default grey; scene materials follow (render_material_index).
    std::vector<Material> out;
    out.reserve(desc.materials.size() + 1);
    out.push_back(Material{});
    for (const MaterialDesc& m : desc.materials) out.push_back(bake_material(m, n_textures, loc, diag, effects));
    return out;
}

// The light tree pays off with many lights but takes seconds to build for hundreds of thousands
// of emissive triangles (a glowing scanned mesh): an interactive re-bake would stall, so such
// scenes choose by power (measured: docs/lights.md).
constexpr size_t kMaxTreeLights = 65536;
}  // namespace

std::shared_ptr<const RenderScene> RenderScene::bake(const SceneDesc& desc, const BakeOptions& opt,
                                                     Diagnostics& diag, const RenderScene* reuse) {
    const auto t_bake = Clock::now();
    auto scene = std::make_shared<RenderScene>();
    RenderScene& s = *scene;
    const FileLoc loc{desc.name, 0};

    // Refuse what would not fit: small objects copied into the flat geometry (within its
    // budget), every other mesh once as an instance.
    std::optional<SceneDesc> refused;
    {
        uint64_t tris = 0, flat = 0;
        std::unordered_set<const MeshDesc*> seen;
        for (const ObjectDesc& o : desc.objects) {
            if (!o.visible || o.mesh < 0 || static_cast<size_t>(o.mesh) >= desc.meshes.size()) continue;
            const MeshDesc* m = &desc.meshes[static_cast<size_t>(o.mesh)];
            const uint64_t n = m->indices.size() / 3;
            if (n <= SceneGeometry::kFlattenObjectTriangles && flat + n <= opt.flatten_triangles) flat += n;
            else if (seen.insert(m).second) tris += n;
        }
        tris += flat;
        if (auto e = check_memory(tris * kBakeBytesPerTriangle, opt.memory_budget,
                                  "rendering " + std::to_string(tris) + " triangles")) {
            diag.error(loc, *e);
            refused = desc;
            refused->objects.clear();
        }
    }
    const SceneDesc& d = refused ? *refused : desc;

    // The sky table (if a new one is needed) bakes on its own thread meanwhile.
    std::future<SkyBake> sky = start_sky_bake(d, opt.background_override, reuse ? &reuse->lighting_ : nullptr);

    // Textures first: materials refer to them.
    s.textures_ = bake_textures(d, reuse ? &reuse->textures_ : nullptr);
    diag.append(s.textures_.diag);
    s.materials_ = bake_materials(d, s.textures_.store->size(), loc, diag, s.effects_);
    s.media_ = bake_media(d, s.materials_, loc, diag, s.effects_);

    if (opt.rebase) s.render_origin_ = choose_render_origin(d, reuse ? &reuse->render_origin_ : nullptr);
    s.geometry_ = SceneGeometry::bake(d, reuse ? &reuse->geometry_ : nullptr, loc, diag, s.effects_,
                                      opt.flatten_triangles, opt.keep_instanced, s.render_origin_);
    s.geometry_.set_traversal(opt.use_bvh, opt.scalar_traversal);
    s.specialize_lobes_ = opt.specialize_lobes;

    AreaLights area = collect_area_lights(s.geometry_, s.materials_, *s.textures_.store);
    s.geometry_.assign_lights(std::move(area.light_of_tri), std::move(area.sphere_light));
    s.lights_ = std::move(area.lights);
    s.emitter_tris_ = std::move(area.triangles);
    s.emitter_uvs_ = std::move(area.uvs);
    if (!s.lights_.empty()) s.effects_.add(Effect::EmissiveGeometry);

    // Background, sun and punctual lights join the area lights (renderer/lights/scene_lighting.h).
    s.lighting_ = bake_lighting(d, opt.background_override, s.geometry_.bounds(), s.lights_, s.effects_, diag,
                                reuse ? &reuse->lighting_ : nullptr, &sky, s.render_origin_);
    const LightSelection selection = s.lights_.size() > kMaxTreeLights ? LightSelection::Power : opt.light_selection;
    s.light_sampler_.build(s.lights_, LightShapes{s.emitter_tris_, s.geometry_.spheres(), s.lighting_.punctual},
                           selection);
    s.bake_seconds_ = std::chrono::duration<double>(Clock::now() - t_bake).count();
    return scene;
}

}  // namespace ptcr
