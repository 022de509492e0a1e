// `ptcr bench [SCENE...]`: the command line of the BVH benchmark (bench/bvh_bench.h).
#include <thread>

#include "cli_common.h"
#include "commands.h"
#include "engine/builtin_scenes.h"

namespace ptcr::cli {

void add_bench_command(CLI::App& app, BenchOptions& opt) {
    CLI::App* cmd = app.add_subcommand(
        "bench", "Ray throughput of the BVH backends (ours SIMD/scalar, brute force, Embree) on the same rays");
    cmd->add_option("scenes", opt.scenes, "Scene files or builtin:NAME (default: the built-ins)");
    cmd->add_option("--json", opt.json, "Write one record per scene x backend x rays x threads");
    cmd->add_option("--threads", opt.threads, "Threads for the all-thread run (default: hardware)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--rays", opt.rays, "Rays per set (default 200000)")->check(CLI::PositiveNumber);
    cmd->add_flag("--no-embree", opt.no_embree, "Skip Embree even when built with it");
    cmd->add_flag("--sweep", opt.sweep, "Also run the BVH-vs-brute-force sweep (16..16384 triangles)");
    cmd->add_option("--backend", opt.backends, "Only these backends (simd, scalar, binary, brute, embree)");
    cmd->add_option("--kind", opt.kinds, "Only these ray sets (primary, diffuse, shadow)");
    cmd->add_option("--sah-bins", opt.sah_bins, "Builder quality knob: SAH bins (default 16)")->check(CLI::Range(2, 64));
    cmd->add_option("--sah-traversal-cost", opt.sah_traversal_cost, "Builder knob: node cost relative to a primitive (default 1)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--wide-width", opt.wide_width, "Node width of the wide BVH: 4 (SSE2) or 8 (AVX2); default by CPU")
        ->check(CLI::IsMember({4, 8}));
    cmd->add_option("--leaf-block", opt.leaf_block, "Builder knob: primitives per SAH leaf test (default 4, the packet size)")
        ->check(CLI::Range(1, 16));
    cmd->add_option("--spatial-splits", opt.spatial_split_alpha,
                    "Builder quality knob: SBVH overlap threshold (e.g. 1e-5; default 0 = off)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--max-leaf", opt.max_leaf, "Builder knob: largest leaf (default 8)")->check(CLI::Range(1, 64));
    cmd->add_flag("--no-check", opt.no_check, "Skip the hit comparison (profiling)");
    cmd->add_option("--repeat", opt.repeat, "Each timing is the best of N runs (default 3; a shared machine's load only slows runs down)")
        ->check(CLI::Range(1, 100));
    cmd->add_flag("--sweep-only", opt.sweep_only, "Run only the sweep");
}


int run_bench(const BenchOptions& opt) {
    std::vector<bench::NamedScene> scenes;
    if (!opt.sweep_only) {
        std::vector<std::string> specs = opt.scenes;
        if (specs.empty())
            for (const auto& b : builtin_scenes()) specs.push_back("builtin:" + b.name);
        for (const std::string& spec : specs) {
            auto desc = load_or_report(spec, true);
            if (!desc) return kExitFailure;
            scenes.push_back({spec, std::move(*desc)});
        }
    }
    auto camera = [](const SceneDesc& desc, const Vec3d& lo, const Vec3d& hi, std::string* error) {
        return choose_camera(desc, "", lo, hi, error);
    };
    return bench::run_bench(opt, scenes, camera) == 0 ? kExitOk : kExitFailure;
}

}  // namespace ptcr::cli
