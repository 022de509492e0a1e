// Times the denoiser on a rendered image, as the viewer runs it on every parameter change:
//   ptcr_denoise_bench [WIDTH HEIGHT [SPP [THREADS]]]     (default 1280 720 4, all cores)
// Renders builtin:cornell once (the film accumulates the guides as it renders), then denoises
// the snapshot 10 times each way and prints the minimum and median milliseconds: as the viewer
// does on a parameter change or a new snapshot with the same guides (the denoiser keeps its
// guide planes), with guides that changed (rebuilt), and as `ptcr render --denoise` does (a
// fresh denoiser). Prints figures; never fails on timing.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "engine/builtin_scenes.h"
#include "renderer/session/denoise.h"
#include "renderer/session/render_session.h"

using namespace ptcr;
using clock_type = std::chrono::steady_clock;

int main(int argc, char** argv) {
    const int w = argc > 2 ? std::atoi(argv[1]) : 1280, h = argc > 2 ? std::atoi(argv[2]) : 720;
    const int spp = argc > 3 ? std::atoi(argv[3]) : 4;
    const int threads = argc > 4 ? std::atoi(argv[4]) : 0;
    if (w < 1 || h < 1 || spp < 1 || threads < 0) {
        std::fprintf(stderr, "usage: ptcr_denoise_bench [WIDTH HEIGHT [SPP [THREADS]]]\n");
        return 2;
    }
    if (threads > 0) omp_set_num_threads(threads);
    SceneDesc desc = make_cornell_box();
    Diagnostics d;
    auto scene = RenderScene::bake(desc, {}, d);
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.spp = static_cast<uint64_t>(spp);
    rs.threads = threads;
    RenderSession session(scene, Camera(desc.cameras[0], w, h), rs);
    session.run();
    const FilmSnapshot snap = session.snapshot();
    // As the viewer runs it (one Denoiser and output buffer kept across runs) and as `ptcr
    // render --denoise` does (a fresh one per image: its memory is allocated and page-faulted in).
    std::vector<double> kept, new_guides, fresh;
    Denoiser denoiser;
    std::vector<float> out, out_g;
    for (int run = 0; run < 10; ++run) {
        auto t0 = clock_type::now();
        DenoiseSettings ds;
        ds.sigma_color = run % 2 ? 4.0f : 4.001f;  // a parameter change, as from the Display panel
        denoiser.run(snap, ds, out);
        kept.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - t0).count());
        t0 = clock_type::now();
        denoiser.run(snap, snap.guide_images(), DenoiseSettings{}, out_g);  // guides rebuilt
        new_guides.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - t0).count());
        denoiser.run(snap, DenoiseSettings{}, out);
        t0 = clock_type::now();
        std::vector<float> out2 = denoise(snap, DenoiseSettings{});
        fresh.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - t0).count());
        if (out.size() != snap.rgb.size() || out != out2 || out_g != out2) return 1;
    }
    std::sort(kept.begin(), kept.end());
    std::sort(fresh.begin(), fresh.end());
    std::sort(new_guides.begin(), new_guides.end());
    std::printf("denoise (a-trous, 5 levels, guides from the film) builtin:cornell %dx%d at %d spp, %d threads\n", w, h,
                spp, threads > 0 ? threads : omp_get_max_threads());
    std::printf("  kept denoiser (viewer)  min %.1f ms  median %.1f ms  max %.1f ms\n", kept.front(), kept[kept.size() / 2],
                kept.back());
    std::printf("  kept, new guides        min %.1f ms  median %.1f ms  max %.1f ms\n", new_guides.front(),
                new_guides[new_guides.size() / 2], new_guides.back());
    std::printf("  fresh denoiser (CLI)    min %.1f ms  median %.1f ms  max %.1f ms\n", fresh.front(),
                fresh[fresh.size() / 2], fresh.back());
    return 0;
}
