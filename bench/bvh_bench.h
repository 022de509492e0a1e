#pragma once
// The BVH benchmark behind `ptcr bench` (docs/performance.md): every backend (wide SIMD BVH, its
// scalar path, the binary BVH, brute force, Embree 3 when built with it) on the same primary,
// diffuse and shadow rays of each scene, checked against each other before timing; `sweep`
// adds BVH against brute force over 16..16384 triangles. Prints tables; optionally writes one
// JSON record per scene x backend x rays x threads. All benchmark code lives in bench/.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/scene_desc.h"

namespace ptcr::bench {

struct BenchOptions {
    std::vector<std::string> scenes;
    std::string json;
    int threads = 0;  ///< 0 = hardware threads
    int rays = 200000;
    bool no_embree = false;
    bool sweep = false, sweep_only = false;
    bool no_check = false;
    int repeat = 3;  ///< each timing is the best of this many runs
    int sah_bins = 0, max_leaf = 0;   ///< 0 = the renderer's defaults
    double sah_traversal_cost = 0.0;
    int leaf_block = 0;               ///< 0 = the renderer's default
    double spatial_split_alpha = 0.0; ///< SBVH knob; 0 = off
    int wide_width = 0;               ///< 4 or 8 forces the wide BVH's node width; 0 = by CPU
    std::vector<std::string> backends, kinds;  ///< empty = all
};

struct NamedScene {
    std::string name;
    SceneDesc desc;
};

/// The camera the primary rays start from, given the scene and its bounds (the CLI's choice:
/// the scene's first camera, or one framing the bounds); empty with `error` set on failure.
using CameraChooser =
    std::function<std::optional<CameraDesc>(const SceneDesc&, const Vec3d& lo, const Vec3d& hi, std::string* error)>;

/// Runs the benchmark over `scenes`; returns 0, or 1 when the JSON file cannot be written.
int run_bench(const BenchOptions& opt, const std::vector<NamedScene>& scenes, const CameraChooser& choose_camera);

}  // namespace ptcr::bench
