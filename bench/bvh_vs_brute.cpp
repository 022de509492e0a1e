// What the BVH buys: closest-hit rays per second with the BVH and with a brute-force loop over
// every primitive, for meshes of 16 to 16384 triangles (PTCR 2.0's BVH-against-brute-force sweep,
// docs/history.md#measurements).
#include <chrono>
#include <cstdio>

#include "engine/mesh_shapes.h"
#include "renderer/scene/render_scene.h"
#include "renderer/sampling/sampler.h"

using namespace ptcr;

int main() {
    std::printf("%8s %14s %14s %9s\n", "tris", "BVH Mrays/s", "brute Mrays/s", "speed-up");
    const int rings_segments[][2] = {{2, 4}, {4, 8}, {8, 16}, {16, 32}, {32, 64}, {64, 128}};
    for (const auto& rs : rings_segments) {
        SceneDesc s;
        ObjectDesc o;
        o.mesh = s.add_mesh(make_sphere_mesh(1.0f, rs[0], rs[1], 0.1f));
        s.add_object(o);
        Diagnostics d;
        BakeOptions brute;
        brute.use_bvh = false;
        auto a = RenderScene::bake(s, {}, d);
        auto b = RenderScene::bake(s, brute, d);
        auto rate = [&](const RenderScene& sc, int n) {
            IndependentSampler smp(1);
            uint64_t hits = 0;
            auto t0 = std::chrono::steady_clock::now();
            for (int i = 0; i < n; ++i) {
                smp.start(0, static_cast<uint64_t>(i));
                Vec3 o3(4.0f * smp.get1d() - 2.0f, 4.0f * smp.get1d() - 2.0f, 3.0f);
                Vec3 t(smp.get1d() - 0.5f, smp.get1d() - 0.5f, 0.0f);
                if (sc.intersect({o3, glm::normalize(t - o3)})) ++hits;
            }
            double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            return hits > 0 ? n / sec * 1e-6 : 0.0;
        };
        size_t tris = a->triangle_count();
        int n_fast = 400000, n_slow = static_cast<int>(std::max<size_t>(2000, 4000000 / tris));
        double ra = rate(*a, n_fast), rb = rate(*b, n_slow);
        std::printf("%8zu %14.2f %14.2f %8.1fx\n", tris, ra, rb, ra / rb);
    }
    return 0;
}
