#pragma once
// The ptcr subcommands. Each registers its options on the CLI11 app and runs after parsing.
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bench/bvh_bench.h"
#include "engine/diagnostics.h"
#include "engine/scene_desc.h"

namespace ptcr::cli {

struct RenderOptions {
    std::string scene;
    int gltf_scene = -1;  ///< --scene N
    std::string sampler;  ///< --sampler; empty = the scene's setting
    std::string debug_view;  ///< --debug-view
    bool aov = false;        ///< --aov: also write albedo, normal, depth and position EXRs
    std::string output;
    long long spp = -1;  ///< -1 = not given
    double time = 0.0;
    int width = 0, height = 0;
    unsigned long long seed = 0;
    int threads = 0;
    int max_bounces = -1;
    int roulette_depth = -2;  ///< -2 = not given, -1 = off
    float clamp_direct = 0.0f, clamp_indirect = 0.0f;  ///< 0 = off
    std::string camera;
    std::string background;
    std::string stats;
    bool quiet = false;
    double exposure = 0.0;
    std::string tonemap;  ///< empty: neutral, or none for debug views
    bool no_bvh = false;
    long long flatten = -1;      ///< --flatten: triangle budget of the flat geometry (-1: default)
    bool denoise = false;        ///< --denoise: write the denoised image, the raw one as OUTPUT.raw.exr
    int denoise_iterations = 5;  ///< --denoise-iterations
    double denoise_median = 0.0; ///< --denoise-median: 3x3 median blend before the wavelet filter
    std::string light_strategy;  ///< --light-strategy: mis, bsdf, nee, mixture
    double noise_target = 0.0;   ///< --noise-target: stop once the estimated relative noise is this
    bool adaptive = false;       ///< --adaptive: adaptive sampling
    // Lighting (render_lights.cpp).
    std::string env;
    std::optional<double> env_intensity, env_rotation, sun_elevation, sun_azimuth, turbidity;
    bool sky = false;
};

void add_render_command(CLI::App& app, RenderOptions& opt);
void add_light_options(CLI::App* cmd, RenderOptions& o);
/// A usage error in the lighting options, if any.
Failure check_light_options(const RenderOptions& o);
/// Applies --env, --sky, --sun-*, --turbidity to the loaded scene.
void apply_light_options(SceneDesc& s, const RenderOptions& o, Diagnostics& diag);
int run_render(const RenderOptions& opt);

struct InfoOptions {
    std::string scene;
    int gltf_scene = -1;  ///< --scene N
    bool json = false;
};
void add_info_command(CLI::App& app, InfoOptions& opt);
int run_info(const InfoOptions& opt);

int run_scenes();

struct ViewOptions {
    std::string scene;
    double exit_after = 0.0;
    std::string screenshot;
    int width = 1280, height = 800;
    int threads = 0;
    bool quiet = false;
    std::vector<std::string> drop;  ///< files put through the drop handler after the first load
    std::string drop_answer;        ///< "add" or "replace" for dropped scenes; empty: ask
    std::string select;             ///< object name to select once loaded
};
void add_view_command(CLI::App& app, ViewOptions& opt);
int run_view(const ViewOptions& opt);
using bench::BenchOptions;  ///< bench/bvh_bench.h
void add_bench_command(CLI::App& app, BenchOptions& opt);
int run_bench(const BenchOptions& opt);
struct ConvergeOptions {
    std::string scene, out, reference, configs;
    long long reference_spp = 0;  ///< 0: not given (4096)
    double budget = 10.0;         ///< seconds per configuration
    int width = 128, height = 0;
    int threads = 0;
    unsigned long long seed = 0;
    bool cpu_time = false;  ///< --cpu-time: measure process CPU time (fairer on a shared machine)
    bool quiet = false;
};
void add_converge_command(CLI::App& app, ConvergeOptions& opt);
int run_converge(const ConvergeOptions& opt);

}  // namespace ptcr::cli
