// Measures what the interactive viewer will depend on: how fast a render session cancels, how
// long a snapshot copy takes, and how soon the first pass is published. Prints figures; never
// fails on timing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "engine/builtin_scenes.h"
#include "renderer/session/render_session.h"

using namespace ptcr;
using clock_type = std::chrono::steady_clock;

static double ms_since(clock_type::time_point t) {
    return std::chrono::duration<double, std::milli>(clock_type::now() - t).count();
}

int main(int argc, char** argv) {
    const int w = argc > 1 ? std::atoi(argv[1]) : 960, h = argc > 2 ? std::atoi(argv[2]) : 720;
    SceneDesc desc = make_cornell_box();
    Diagnostics d;
    auto scene = RenderScene::bake(desc, {}, d);
    Camera cam(desc.cameras[0], w, h);
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.spp = 0;

    std::vector<double> cancel_ms, first_ms;
    for (int run = 0; run < 10; ++run) {
        RenderSession s(scene, cam, rs);
        auto t0 = clock_type::now();
        s.start();
        while (s.progress().passes == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
        first_ms.push_back(ms_since(t0));
        std::this_thread::sleep_for(std::chrono::milliseconds(50 + 37 * run));  // mid-pass
        auto t1 = clock_type::now();
        s.cancel();
        s.wait();
        cancel_ms.push_back(ms_since(t1));
    }
    RenderSession s(scene, cam, rs);
    s.start();
    while (s.progress().passes == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    auto t2 = clock_type::now();
    const int copies = 20;
    for (int i = 0; i < copies; ++i) {
        FilmSnapshot snap = s.snapshot();
        if (snap.width != w) return 1;
    }
    double snap_ms = ms_since(t2) / copies;
    auto t3 = clock_type::now();
    for (int i = 0; i < copies; ++i)
        if (s.published()->width != w) return 1;
    double shared_ms = ms_since(t3) / copies;
    s.cancel();
    s.wait();
    std::sort(cancel_ms.begin(), cancel_ms.end());
    std::sort(first_ms.begin(), first_ms.end());
    std::printf("render session, builtin:cornell %dx%d, %u threads\n", w, h, std::thread::hardware_concurrency());
    std::printf("  first pass published after   median %7.1f ms  max %7.1f ms\n", first_ms[first_ms.size() / 2], first_ms.back());
    std::printf("  cancel -> workers stopped     median %7.2f ms  max %7.2f ms\n", cancel_ms[cancel_ms.size() / 2], cancel_ms.back());
    std::printf("  snapshot copy                 mean   %7.2f ms\n", snap_ms);
    std::printf("  published snapshot (shared)   mean   %7.4f ms\n", shared_ms);
    return 0;
}
