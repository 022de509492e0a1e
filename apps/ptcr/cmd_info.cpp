// `ptcr info SCENE` and `ptcr scenes`.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "engine/builtin_scenes.h"
#include "renderer/scene/render_scene.h"

namespace ptcr::cli {

void add_info_command(CLI::App& app, InfoOptions& opt) {
    CLI::App* cmd = app.add_subcommand(
        "info", "Print counts, bounds, cameras, lights, materials and the effects a scene calls for");
    cmd->add_option("scene", opt.scene, "Scene file or builtin:NAME")->required();
    cmd->add_flag("--json", opt.json, "Print JSON instead of text");
    cmd->add_option("--scene", opt.gltf_scene, "glTF: index of the scene to load (default: the file's default)")
        ->check(CLI::NonNegativeNumber);
}

int run_scenes() {
    for (const auto& s : builtin_scenes()) std::printf("builtin:%-16s %s\n", s.name.c_str(), s.description.c_str());
    return kExitOk;
}

int run_info(const InfoOptions& opt) {
    auto desc = load_or_report(opt.scene, opt.json, LoadOptions{opt.gltf_scene});
    if (!desc) return kExitFailure;
    Diagnostics diag;
    auto scene = RenderScene::bake(*desc, {}, diag);
    report(diag, opt.json);
    const Aabb b = scene->bounds();
    const auto [lo, hi] = scene->world_bounds();
    double power = 0.0;
    for (const Light& l : scene->lights()) power += l.power();

    nlohmann::json j;
    j["scene"] = opt.scene;
    j["objects"] = desc->objects.size();
    j["meshes"] = desc->meshes.size();
    j["triangles"] = scene->triangle_count();
    j["spheres"] = scene->sphere_count();
    j["materials"] = nlohmann::json::array();
    for (const MaterialDesc& m : desc->materials) {
        j["materials"].push_back({{"name", m.name},
                                  {"base_color", {m.base_color.x, m.base_color.y, m.base_color.z}},
                                  {"emission", {m.emission.x, m.emission.y, m.emission.z}}});
    }
    const SceneLighting& lt = scene->lighting();
    size_t area = 0;
    for (const Light& l : scene->lights()) area += l.is_area() ? 1 : 0;
    static const char* const kBg[] = {"constant", "map", "sky"};
    j["lights"] = {{"emissive_primitives", area}, {"punctual", lt.punctual.size()},
                   {"sun", lt.sun.has_value()}, {"environment", lt.env_light >= 0},
                   {"total_power_lum", power}};
    if (lt.sun) {
        const Vec3& e = lt.sun->irradiance();
        j["sun"] = {{"irradiance", {e.x, e.y, e.z}}, {"delta", lt.sun->delta()}};
    }
    j["background_kind"] = kBg[static_cast<int>(lt.background_kind)];
    if (lt.env) j["environment"] = {{"source", lt.env_source}, {"width", lt.env->width()}, {"height", lt.env->height()}};
    j["cameras"] = nlohmann::json::array();
    for (const CameraDesc& c : desc->cameras)
        j["cameras"].push_back({{"name", c.name},
                                {"position", {c.position.x, c.position.y, c.position.z}},
                                {"target", {c.target.x, c.target.y, c.target.z}},
                                {"vfov_deg", c.vfov_deg},
                                {"aperture_radius", effective_aperture_radius(c)}});
    if (!b.empty()) j["bounds"] = {{"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}};
    const Vec3& bg = scene->background();
    j["background"] = {bg.x, bg.y, bg.z};
    auto effects = scene->effects().names();
    bool dof = false;
    for (const CameraDesc& c : desc->cameras) dof = dof || effective_aperture_radius(c) > 0.0;
    if (dof) effects.push_back("depth_of_field");
    j["effects"] = effects;
    const RenderScene::BvhSummary bs = scene->bvh_summary();
    j["bvh"] = {{"instances", bs.instances}, {"geometries", bs.geometries}, {"nodes", bs.nodes},
                {"top_nodes", bs.top_nodes}, {"bytes", scene->geometry_bytes()},
                {"build_seconds", scene->bvh_build_seconds()}};
    if (opt.json) {
        std::printf("%s\n", j.dump(2).c_str());
        return kExitOk;
    }
    std::printf("scene      %s\n", opt.scene.c_str());
    std::printf("objects    %zu (%zu meshes, %zu triangles, %zu spheres)\n", desc->objects.size(),
                desc->meshes.size(), scene->triangle_count(), scene->sphere_count());
    if (!b.empty())
        std::printf("bounds     (%g, %g, %g) .. (%g, %g, %g)\n", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    std::printf("cameras    %zu\n", desc->cameras.size());
    for (size_t i = 0; i < desc->cameras.size(); ++i) {
        const CameraDesc& c = desc->cameras[i];
        std::printf("  %zu '%s'  pos (%g, %g, %g)  target (%g, %g, %g)  vfov %g deg%s\n", i, c.name.c_str(),
                    c.position.x, c.position.y, c.position.z, c.target.x, c.target.y, c.target.z, c.vfov_deg,
                    effective_aperture_radius(c) > 0 ? "  thin lens" : "");
    }
    std::printf("lights     %zu emissive primitives, %zu punctual%s%s, total power %g (luminance W)\n", area,
                lt.punctual.size(), lt.sun ? ", sun" : "", lt.env_light >= 0 ? ", environment" : "", power);
    if (lt.sun)
        std::printf("  sun      irradiance (%g, %g, %g)%s\n", double(lt.sun->irradiance().x), double(lt.sun->irradiance().y),
                    double(lt.sun->irradiance().z), lt.sun->delta() ? ", delta (hard shadows)" : "");
    if (lt.env)
        std::printf("  env      %s %s (%dx%d table)\n", kBg[static_cast<int>(lt.background_kind)], lt.env_source.c_str(),
                    lt.env->width(), lt.env->height());
    std::printf("materials  %zu\n", desc->materials.size());
    for (const MaterialDesc& m : desc->materials)
        std::printf("  '%s'  base (%g, %g, %g)%s\n", m.name.c_str(), double(m.base_color.x), double(m.base_color.y),
                    double(m.base_color.z), max_component(m.emission) > 0 ? "  emissive" : "");
    if (lt.env) std::printf("background %s\n", kBg[static_cast<int>(lt.background_kind)]);
    else std::printf("background (%g, %g, %g)\n", double(bg.x), double(bg.y), double(bg.z));
    std::string e;
    for (const auto& n : effects) e += (e.empty() ? "" : ", ") + n;
    std::printf("effects    %s\n", e.empty() ? "(none)" : e.c_str());
    std::printf("bvh        two levels: %zu instances of %zu geometries, %zu wide nodes (%zu in the top level), "
                "%.1f MiB, built in %.3f s\n", bs.instances, bs.geometries, bs.nodes, bs.top_nodes,
                double(scene->geometry_bytes()) / 1048576.0, scene->bvh_build_seconds());
    return kExitOk;
}

}  // namespace ptcr::cli
