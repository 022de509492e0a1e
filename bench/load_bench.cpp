// Load benchmark: for each scene given on the command line, the time to parse the file, to bake
// the render scene (BVH build shown separately) and the process's peak resident memory; then
// what an interactive move costs: copying the scene description (the viewer sends a copy per
// edit) and re-baking with the previous bake reused after moving the first object; then a
// drag step as the viewer bakes it (the moved object selected, so kept out of the flat
// geometry: BakeOptions::keep_instanced); then after displacing the first mesh's vertices
// (its BVH is refit, not rebuilt).
//   ptcr_load_bench [--repeat N] SCENE...
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "engine/scene_loader.h"
#include "renderer/scene/render_scene.h"

namespace {
double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double peak_rss_mib() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: kilobytes
}
}  // namespace

int main(int argc, char** argv) {
    int repeat = 1;
    std::vector<std::string> scenes;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else scenes.emplace_back(argv[i]);
    }
    if (scenes.empty()) {
        std::fprintf(stderr, "usage: ptcr_load_bench [--repeat N] SCENE...\n");
        return 2;
    }
    std::printf("%-40s %10s %8s %8s %8s %8s %9s %8s %8s %8s %8s\n", "scene", "triangles", "load s", "bake s",
                "bvh s", "ready s", "peak MiB", "copy ms", "move ms", "drag ms", "refit ms");
    for (const std::string& spec : scenes) {
        for (int r = 0; r < repeat; ++r) {
            double t0 = now();
            ptcr::LoadResult lr = ptcr::load_scene(spec);
            double t1 = now();
            if (!lr.scene) {
                for (const auto& d : lr.diagnostics.all())
                    std::fprintf(stderr, "%s\n", ptcr::format_diagnostic(d).c_str());
                return 1;
            }
            ptcr::Diagnostics diag;
            auto scene = ptcr::RenderScene::bake(*lr.scene, {}, diag);
            double t2 = now();
            const double rss = peak_rss_mib();
            // An interactive move: copy the description, move an object, re-bake reusing.
            double t3 = now();
            ptcr::SceneDesc moved = *lr.scene;
            double t4 = now();
            double move_s = -1.0, drag_s = -1.0, refit_s = -1.0;
            if (!moved.objects.empty()) {
                moved.objects[0].transform = ptcr::compose_trs(ptcr::Vec3d(0.1, 0.2, 0.0), ptcr::Vec3d(0.0, 15.0, 0.0),
                                                               ptcr::Vec3d(1.0)) * moved.objects[0].transform;
                ptcr::Diagnostics d2;
                double t5 = now();
                auto again = ptcr::RenderScene::bake(moved, {}, d2, scene.get());
                move_s = now() - t5;
                // Dragging the selected object: its first step takes it out of the flat
                // geometry, the next ones (timed) re-bake only the top level.
                ptcr::BakeOptions sel;
                sel.keep_instanced = 0;
                auto first_step = ptcr::RenderScene::bake(moved, sel, d2, again.get());
                moved.objects[0].transform = ptcr::compose_trs(ptcr::Vec3d(0.05, 0.0, 0.0), ptcr::Vec3d(0.0), ptcr::Vec3d(1.0)) *
                                             moved.objects[0].transform;
                double t7 = now();
                auto next_step = ptcr::RenderScene::bake(moved, sel, d2, first_step.get());
                drag_s = now() - t7;
                if (!moved.meshes.empty()) {
                    for (ptcr::Vec3& p : moved.meshes.edit(0).positions) p *= 1.01f;
                    ptcr::Diagnostics d3;
                    double t6 = now();
                    auto refit = ptcr::RenderScene::bake(moved, {}, d3, again.get());
                    refit_s = refit->geometries_refit() ? now() - t6 : -1.0;
                }
            }
            std::string name = spec.size() > 40 ? "..." + spec.substr(spec.size() - 37) : spec;
            std::printf("%-40s %10zu %8.3f %8.3f %8.3f %8.3f %9.1f %8.2f %8.2f %8.2f %8.1f\n", name.c_str(),
                        scene->triangle_count(), t1 - t0, t2 - t1, scene->bvh_build_seconds(), t2 - t0, rss,
                        (t4 - t3) * 1e3, move_s * 1e3, drag_s * 1e3, refit_s * 1e3);
        }
    }
    return 0;
}
