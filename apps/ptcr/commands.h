#pragma once
// The ptcr subcommands. Each registers its options on the CLI11 app and runs after parsing.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace ptcr::cli {

struct RenderOptions {
    std::string scene;
    std::string output;
    long long spp = -1;  ///< -1 = not given
    double time = 0.0;
    int width = 0, height = 0;
    unsigned long long seed = 0;
    int threads = 0;
    int max_bounces = -1;
    std::string camera;
    std::string background;
    std::string stats;
    bool quiet = false;
    double exposure = 0.0;
    std::string tonemap = "neutral";
    bool no_bvh = false;
};

void add_render_command(CLI::App& app, RenderOptions& opt);
int run_render(const RenderOptions& opt);

struct InfoOptions {
    std::string scene;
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
};
void add_view_command(CLI::App& app, ViewOptions& opt);
int run_view(const ViewOptions& opt);

}  // namespace ptcr::cli
