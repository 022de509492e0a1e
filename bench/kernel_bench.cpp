// Specialized against all-effects kernels: renders each built-in scene (or the scenes given)
// with the integrator specialized for the effects the scene calls for and with the kernel that
// handles every effect, checks that the two images agree statistically, and prints the speed
// ratio. Then the cost of absent lobes: the same render with materials that have no sheen,
// clear coat or transmission shaded by the base-lobes BSDF and by the full model (the images
// must be identical; the ratio is what the absent lobes would cost without the
// specialization). Prints figures; never fails on timing.
//   ptcr_kernel_bench [--spp N] [--size W] [SCENE...]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "engine/builtin_scenes.h"
#include "engine/scene_loader.h"
#include "renderer/session/render_session.h"

using namespace ptcr;

namespace {

struct Run {
    FilmSnapshot snap;
    double seconds;
};

Run render(const std::shared_ptr<const RenderScene>& scene, const CameraDesc& cd, int size, uint64_t spp,
           bool all_effects, uint64_t seed = 0) {
    RenderSettings rs;
    rs.width = size;
    rs.height = size;
    rs.spp = spp;
    rs.seed = seed ? seed : all_effects ? 2 : 1;  // independent estimates unless given
    rs.integrator.all_effects_kernel = all_effects;
    Camera cam(cd, size, size);
    RenderSession s(scene, cam, rs);
    auto t0 = std::chrono::steady_clock::now();
    s.run();
    double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {s.snapshot(), sec};
}

// Mean z^2 of the per-pixel luminance difference over its estimated variance (about 1 when the
// two kernels compute the same expectation), over pixels with some variance.
double mean_z2(const FilmSnapshot& a, const FilmSnapshot& b) {
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < a.variance.size(); ++i) {
        auto lum = [](const FilmSnapshot& s, size_t p) {
            return 0.2126 * double(s.rgb[3 * p]) + 0.7152 * double(s.rgb[3 * p + 1]) +
                   0.0722 * double(s.rgb[3 * p + 2]);
        };
        double v = static_cast<double>(a.variance[i]) + static_cast<double>(b.variance[i]);
        if (!(v > 1e-12)) continue;
        double d = lum(a, i) - lum(b, i);
        sum += d * d / v;
        ++n;
    }
    return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
    uint64_t spp = 32;
    int size = 96;
    std::vector<std::string> specs;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--spp") && i + 1 < argc) spp = std::strtoull(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--size") && i + 1 < argc) size = std::atoi(argv[++i]);
        else specs.emplace_back(argv[i]);
    }
    if (specs.empty())
        for (const auto& b : builtin_scenes())
            if (b.name.rfind("furnace", 0) != 0) specs.push_back("builtin:" + b.name);
    std::printf("%dx%d, %llu spp; z2 ~ 1 when both kernels agree\n", size, size,
                static_cast<unsigned long long>(spp));
    std::printf("%-24s %-40s %9s %9s %7s %6s\n", "scene", "effects", "special s", "all s", "ratio", "z2");
    for (const std::string& spec : specs) {
        LoadResult lr = load_scene(spec);
        if (!lr.scene || lr.scene->cameras.empty()) {
            std::printf("%-24s (cannot load or no camera)\n", spec.c_str());
            continue;
        }
        Diagnostics d;
        auto scene = RenderScene::bake(*lr.scene, {}, d);
        // Interleaved repeats, the faster of each: the machine may be busy.
        Run a = render(scene, lr.scene->cameras[0], size, spp, false);
        Run b = render(scene, lr.scene->cameras[0], size, spp, true);
        for (int rep = 0; rep < 2; ++rep) {
            a.seconds = std::min(a.seconds, render(scene, lr.scene->cameras[0], size, spp, false).seconds);
            b.seconds = std::min(b.seconds, render(scene, lr.scene->cameras[0], size, spp, true).seconds);
        }
        std::string eff;
        for (const auto& e : scene->effects().names()) eff += (eff.empty() ? "" : ",") + e;
        if (eff.size() > 40) eff = eff.substr(0, 37) + "...";
        std::printf("%-24s %-40s %9.3f %9.3f %6.2fx %6.2f\n", spec.c_str(), eff.c_str(), a.seconds, b.seconds,
                    b.seconds / a.seconds, mean_z2(a.snap, b.snap));
    }
    std::printf("\nabsent lobes: base-lobes BSDF against the full model for materials without sheen, clear coat "
                "and transmission (same seed: the images must be identical)\n");
    std::printf("%-24s %9s %9s %12s %s\n", "scene", "base s", "full s", "lobe cost", "image");
    for (const std::string& spec : specs) {
        LoadResult lr = load_scene(spec);
        if (!lr.scene || lr.scene->cameras.empty()) continue;
        Diagnostics d;
        BakeOptions full_opt;
        full_opt.specialize_lobes = false;
        auto base = RenderScene::bake(*lr.scene, {}, d);
        auto full = RenderScene::bake(*lr.scene, full_opt, d);
        const CameraDesc& cam = lr.scene->cameras[0];
        Run a = render(base, cam, size, spp, false, 1);
        Run b = render(full, cam, size, spp, false, 1);
        for (int rep = 0; rep < 2; ++rep) {
            a.seconds = std::min(a.seconds, render(base, cam, size, spp, false, 1).seconds);
            b.seconds = std::min(b.seconds, render(full, cam, size, spp, false, 1).seconds);
        }
        std::printf("%-24s %9.3f %9.3f %+11.1f%% %s\n", spec.c_str(), a.seconds, b.seconds,
                    100.0 * (b.seconds / a.seconds - 1.0), a.snap.rgb == b.snap.rgb ? "identical" : "DIFFERENT");
    }
    return 0;
}
