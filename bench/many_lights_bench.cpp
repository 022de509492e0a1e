// Light tree against power-proportional light selection on many-light scenes. For each scene:
// a high-spp reference (light tree), then both selections at equal sample counts and at equal
// time, printing relMSE against the reference and timings. Prints figures; never fails.
//   ptcr_many_lights_bench [--lights N] [--size W] [--spp S] [--ref-spp R] [SCENE...]
// PTCR_BENCH_DUMP=DIR writes the reference and equal-spp images there as PNG.
// With no SCENE: a generated grid of N lights (default 1024) over a floor, and builtin:seed-glow-fog.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "engine/builtin_scenes.h"
#include "engine/scene_loader.h"
#include "renderer/image/image_io.h"
#include "renderer/session/render_session.h"

using namespace ptcr;

namespace {

// A floor under a jittered grid of `n` small lights (one-sided quads facing down and point
// lights) whose powers span three decades. The camera sees the quads' dark backs, so pixel
// noise comes from lighting the floor, not from sub-pixel emitters.
SceneDesc grid_scene(int n) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    SceneDesc s;
    s.name = "grid-" + std::to_string(n);
    ObjectDesc f;
    f.shape = ShapeKind::Quad;
    f.material = s.add_material(diffuse_material("floor", Vec3(0.6f)));
    f.transform = scale_matrix({12, 1, 12});
    s.add_object(f);
    const int side = std::max(1, int(std::ceil(std::sqrt(double(n)))));
    for (int i = 0; i < n; ++i) {
        const double x = -10.0 + 20.0 * (double(i % side) + 0.5) / side + 0.3 * double(U(rng) - 0.5f);
        const double z = -10.0 + 20.0 * (double(i / side) + 0.5) / side + 0.3 * double(U(rng) - 0.5f);
        const Vec3d pos(x, 0.3 + 0.5 * double(U(rng)), z);
        const float power = std::pow(10.0f, 3.0f * U(rng) - 1.0f);
        const Vec3 col(0.5f + 0.5f * U(rng), 0.5f + 0.5f * U(rng), 0.5f + 0.5f * U(rng));
        if (i % 5 == 4) {
            LightDesc l;
            l.color = col;
            l.intensity = 0.01f * power;
            l.transform = compose_trs(pos, {0, 0, 0}, {1, 1, 1});
            s.lights.push_back(l);
            continue;
        }
        ObjectDesc o;
        o.material = s.add_material(diffuse_material("lamp" + std::to_string(i), Vec3(0.0f), col * power));
        o.shape = ShapeKind::Quad;
        o.transform = compose_trs(pos, {180, 0, 0}, {0.05, 1, 0.05});
        s.add_object(o);
    }
    CameraDesc cam;
    cam.position = {0, 7, 11};
    cam.target = {0, 0, 0};
    cam.vfov_deg = 55;
    s.add_camera(cam);
    return s;
}

struct Run {
    FilmSnapshot snap;
    double seconds;
};

Run render(const std::shared_ptr<const RenderScene>& scene, const CameraDesc& cd, int size, uint64_t spp,
           uint64_t seed) {
    RenderSettings rs;
    rs.width = size;
    rs.height = size;
    rs.spp = spp;
    rs.seed = seed;
    Camera cam(cd, size, size);
    RenderSession s(scene, cam, rs);
    auto t0 = std::chrono::steady_clock::now();
    s.run();
    return {s.snapshot(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

// Mean over pixels of (x - ref)^2 / (ref^2 + 1e-2), on luminance.
double rel_mse(const FilmSnapshot& a, const FilmSnapshot& ref) {
    double sum = 0;
    const size_t n = size_t(a.width) * size_t(a.height);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const double v = double(luminance(a.pixel(x, y))), r = double(luminance(ref.pixel(x, y)));
            sum += (v - r) * (v - r) / (r * r + 1e-2);
        }
    return sum / double(n);
}

void bench(const SceneDesc& desc, int size, uint64_t spp, uint64_t ref_spp) {
    std::shared_ptr<const RenderScene> sc[2];
    const char* names[2] = {"power", "tree"};
    for (int k = 0; k < 2; ++k) {
        Diagnostics diag;
        BakeOptions opt;
        opt.light_selection = k == 0 ? LightSelection::Power : LightSelection::Tree;
        auto t0 = std::chrono::steady_clock::now();
        sc[k] = RenderScene::bake(desc, opt, diag);
        const double bt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("%s: %zu lights; bake with %s selection %.2f s", desc.name.c_str(), sc[k]->lights().size(),
                    names[k], bt);
        if (k == 1)
            std::printf(" (tree: %zu nodes, depth %d)", sc[k]->light_sampler().tree().node_count(),
                        sc[k]->light_sampler().tree().depth());
        std::printf("\n");
    }
    const CameraDesc& cd = desc.cameras.at(0);
    Run ref = render(sc[1], cd, size, ref_spp, 99);
    std::printf("  reference: tree, %llu spp, %.1f s\n", static_cast<unsigned long long>(ref_spp), ref.seconds);
    Run eq[2];
    for (int k = 0; k < 2; ++k) eq[k] = render(sc[k], cd, size, spp, uint64_t(k + 1));
    std::printf("  equal spp (%llu):  power relMSE %.4g in %.2f s | tree relMSE %.4g in %.2f s | error ratio %.2f\n",
                static_cast<unsigned long long>(spp), rel_mse(eq[0].snap, ref.snap), eq[0].seconds,
                rel_mse(eq[1].snap, ref.snap), eq[1].seconds,
                rel_mse(eq[0].snap, ref.snap) / rel_mse(eq[1].snap, ref.snap));
    if (const char* dir = std::getenv("PTCR_BENCH_DUMP")) {  // images to look at
        const std::string base = std::string(dir) + "/" + desc.name;
        write_image(base + "-ref.png", Image::rgb(size, size, ref.snap.rgb));
        write_image(base + "-power.png", Image::rgb(size, size, eq[0].snap.rgb));
        write_image(base + "-tree.png", Image::rgb(size, size, eq[1].snap.rgb));
    }
    // Equal time: the power sampler gets the samples it can take in the tree's time.
    const double per_spp = eq[0].seconds / double(spp);
    const auto spp_p = std::max<uint64_t>(1, uint64_t(std::llround(eq[1].seconds / per_spp)));
    Run pt = render(sc[0], cd, size, spp_p, 3);
    const double e_p = rel_mse(pt.snap, ref.snap), e_t = rel_mse(eq[1].snap, ref.snap);
    std::printf("  equal time: power %llu spp relMSE %.4g in %.2f s | tree %llu spp relMSE %.4g in %.2f s\n",
                static_cast<unsigned long long>(spp_p), e_p, pt.seconds, static_cast<unsigned long long>(spp), e_t,
                eq[1].seconds);
    // Efficiency (1 / (relMSE x time)) ratio corrects for the remaining time difference.
    std::printf("  gain: relMSE ratio at equal time %.2f, efficiency ratio %.2f\n", e_p / e_t,
                (e_p * pt.seconds) / (e_t * eq[1].seconds));
}

}  // namespace

int main(int argc, char** argv) {
    int size = 96, lights = 1024;
    uint64_t spp = 16, ref_spp = 512;
    std::vector<std::string> scenes;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--size") && i + 1 < argc) size = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--spp") && i + 1 < argc) spp = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--ref-spp") && i + 1 < argc) ref_spp = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--lights") && i + 1 < argc) lights = std::atoi(argv[++i]);
        else scenes.push_back(argv[i]);
    }
    if (size < 8 || spp < 1 || ref_spp < spp || lights < 1) {
        std::fprintf(stderr, "usage: ptcr_many_lights_bench [--lights N] [--size W] [--spp S] [--ref-spp R] [SCENE...]\n");
        return 2;
    }
    if (scenes.empty()) scenes = {"grid", "builtin:seed-glow-fog"};
    for (const std::string& name : scenes) {
        if (name == "grid") {
            bench(grid_scene(lights), size, spp, ref_spp);
            continue;
        }
        LoadResult lr = load_scene(name);
        if (!lr.scene || lr.scene->cameras.empty()) {
            std::fprintf(stderr, "%s: cannot load or no camera\n", name.c_str());
            continue;
        }
        bench(*lr.scene, size, spp, ref_spp);
    }
    return 0;
}
