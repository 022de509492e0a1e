// `ptcr converge SCENE --out DIR`: what accuracy costs in time. Renders each configuration
// (light strategy, sampler, bounce limit, denoising, adaptive sampling) at doubling sample
// counts until a time budget, measures the error against a reference and writes a CSV, log-log
// plots of error against time and a markdown summary (docs/accuracy-vs-time.md).
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_common.h"
#include "commands.h"
#include "converge.h"
#include "plot.h"
#include "renderer/integrator/aov.h"
#include "renderer/session/denoise.h"
#include "renderer/session/error_metrics.h"
#include "renderer/image/image_io.h"
#include "renderer/scene/render_scene.h"
#include "renderer/session/render_session.h"

namespace ptcr::cli {

namespace {
using clock_type = std::chrono::steady_clock;
constexpr int kUnlimitedBounces = 1000;  // Russian roulette ends paths long before this

std::string sanitize(const std::string& s) {
    std::string o;
    for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? c : '_';
    return o;
}

struct Setup {
    std::shared_ptr<const RenderScene> scene;
    Camera camera;
    RenderSettings base;
};

FilmSnapshot render_once(const Setup& su, const RenderSettings& rs, double* seconds) {
    RenderSession session(su.scene, su.camera, rs);
    session.run();
    *seconds = session.progress().seconds;
    return session.snapshot();
}
}  // namespace

const std::vector<ConvergeConfig>& converge_configs() {
    static const std::vector<ConvergeConfig> k = [] {
        std::vector<ConvergeConfig> v;
        auto add = [&](std::string name, std::string group, auto f) {
            ConvergeConfig c{std::move(name), std::move(group), {}};
            f(c);
            v.push_back(std::move(c));
        };
        add("mis", "strategy", [](ConvergeConfig&) {});
        add("bsdf-only", "strategy", [](ConvergeConfig& c) { c.strategy = LightStrategy::BsdfOnly; });
        add("nee-only", "strategy", [](ConvergeConfig& c) { c.strategy = LightStrategy::NeeOnly; });
        add("mixture", "strategy", [](ConvergeConfig& c) { c.strategy = LightStrategy::Mixture; });
        add("independent", "sampler", [](ConvergeConfig& c) { c.sampler = SamplerKind::Independent; });
        add("roulette-1", "roulette", [](ConvergeConfig& c) { c.roulette_depth = 1; });
        for (int b : {1, 2, 4, 8})
            add("bounces-" + std::to_string(b), "bounces", [b](ConvergeConfig& c) { c.max_bounces = b; });
        add("denoise", "denoise", [](ConvergeConfig& c) { c.denoise = true; });
        add("denoise-median", "denoise", [](ConvergeConfig& c) { c.denoise = true, c.median = 1.0f; });
        add("adaptive", "adaptive", [](ConvergeConfig& c) { c.adaptive = true; });
        return v;
    }();
    return k;
}

double time_to_reach(const std::vector<ConvergePoint>& pts, double target) {
    for (size_t i = 0; i < pts.size(); ++i) {
        if (!(pts[i].m.relmse <= target)) continue;
        if (i == 0) return pts[0].seconds;
        const ConvergePoint &a = pts[i - 1], &b = pts[i];
        if (!(a.seconds > 0 && b.seconds > 0 && a.m.relmse > 0 && b.m.relmse > 0)) return b.seconds;
        double la = std::log(a.m.relmse), lb = std::log(b.m.relmse), lt = std::log(target);
        double t = la == lb ? 1.0 : (lt - la) / (lb - la);
        return std::exp(std::log(a.seconds) + t * (std::log(b.seconds) - std::log(a.seconds)));
    }
    return -1.0;
}

double error_at_time(const std::vector<ConvergePoint>& pts, double seconds) {
    for (size_t i = 1; i < pts.size(); ++i) {
        const ConvergePoint &a = pts[i - 1], &b = pts[i];
        if (seconds < a.seconds || seconds > b.seconds) continue;
        if (!(a.seconds > 0 && a.m.relmse > 0 && b.m.relmse > 0) || a.seconds == b.seconds) return b.m.relmse;
        double t = (std::log(seconds) - std::log(a.seconds)) / (std::log(b.seconds) - std::log(a.seconds));
        return std::exp(std::log(a.m.relmse) + t * (std::log(b.m.relmse) - std::log(a.m.relmse)));
    }
    if (!pts.empty() && seconds == pts.front().seconds) return pts.front().m.relmse;
    return -1.0;
}

void add_converge_command(CLI::App& app, ConvergeOptions& o) {
    CLI::App* cmd = app.add_subcommand("converge", "Measure error against time for several render configurations");
    cmd->add_option("scene", o.scene, "Scene file or builtin:NAME")->required();
    cmd->add_option("--out", o.out, "Output directory (CSV, plots, summary, cached reference)")->required();
    cmd->add_option("--reference", o.reference, "Reference image (.exr or .pfm, same size)");
    cmd->add_option("--reference-spp", o.reference_spp, "Samples per pixel of the rendered reference (default 4096)")
        ->check(CLI::Range(1ll, 1000000000ll));
    cmd->add_option("--budget", o.budget, "Seconds per configuration (default 10)")->check(CLI::Range(0.001, 1e6));
    cmd->add_option("--width", o.width, "Image width (default 128)")->check(CLI::Range(1, 4096));
    cmd->add_option("--height", o.height, "Image height (default: from the camera's aspect)")->check(CLI::Range(1, 4096));
    cmd->add_option("--configs", o.configs, "Comma-separated configurations (default all): mis, bsdf-only, "
                    "nee-only, mixture, sobol, bounces-1, bounces-2, bounces-4, bounces-8, denoise, denoise-median, adaptive");
    cmd->add_option("--threads", o.threads, "Worker threads (default: all cores)")->check(CLI::Range(0, 4096));
    cmd->add_option("--seed", o.seed, "Random seed");
    cmd->add_flag("--cpu-time", o.cpu_time, "Plot and summarise CPU seconds (all threads) instead of wall "
                  "seconds: steadier on a machine shared with other work");
    cmd->add_flag("-q,--quiet", o.quiet, "No progress lines");
}

namespace {

// The configurations --configs names (all by default); a usage message for an unknown one.
Failure select_configs(const ConvergeOptions& o, std::vector<ConvergeConfig>& configs) {
    if (o.configs.empty()) {
        configs = converge_configs();
        return std::nullopt;
    }
    std::stringstream ss(o.configs);
    std::string name;
    while (std::getline(ss, name, ',')) {
        bool found = false;
        for (const auto& c : converge_configs())
            if (c.name == name) configs.push_back(c), found = true;
        if (!found) return "unknown configuration '" + name + "' (see --help)";
    }
    return std::nullopt;
}

// The reference image: --reference, else one cached in DIR, else rendered once (with a seed
// independent of the measured renders) and cached. `note` says which, for the summary.
Failure reference_image(const ConvergeOptions& o, const Setup& su, const SceneDesc& desc, long long ref_spp,
                        std::vector<float>& ref, std::string& note) {
    const int w = su.base.width, h = su.base.height;
    if (!o.reference.empty()) {
        ImageLoadResult loaded = load_image_rgb(o.reference);
        if (!loaded.image) return loaded.error;  // names the file
        const Image& img = *loaded.image;
        if (img.width != w || img.height != h)
            return o.reference + ": the reference is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                   ", the renders " + std::to_string(w) + "x" + std::to_string(h) + " (use --width/--height)";
        ref = img.f32;
        note = "loaded from `" + o.reference + "`";
        return std::nullopt;
    }
    std::string name = (desc.name.empty() ? sanitize(o.scene) : sanitize(desc.name));
    std::string path = (std::filesystem::path(o.out) / ("reference-" + name + "-" + std::to_string(w) + "x" +
                        std::to_string(h) + "-" + std::to_string(ref_spp) + "spp-seed" + std::to_string(o.seed) + ".exr")).string();
    if (auto img = load_image_rgb(path).image; img && img->width == w && img->height == h) {
        ref = std::move(img->f32);
        note = std::to_string(ref_spp) + " spp, cached in `" + std::filesystem::path(path).filename().string() + "`";
        return std::nullopt;
    }
    if (!o.quiet) std::fprintf(stderr, "rendering the reference: %dx%d, %lld spp\n", w, h, ref_spp);
    RenderSettings rs = su.base;
    rs.spp = static_cast<uint64_t>(ref_spp);
    rs.max_pass_spp = 64;
    rs.seed = o.seed + 0x9e3779b97f4a7c15ull;  // independent of the measured renders
    double secs = 0;
    FilmSnapshot snap = render_once(su, rs, &secs);
    const double ref_relmse_estimate = estimate_noise(snap).relmse;
    ref = snap.rgb;
    if (auto err = write_image(path, Image::rgb(w, h, ref))) return path + ": " + *err;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%lld spp (%.1f s, estimated relMSE %.2g: the floor of the measured errors)",
                  ref_spp, secs, ref_relmse_estimate);
    note = buf + std::string(", cached in `") + std::filesystem::path(path).filename().string() + "`";
    return std::nullopt;
}

// Renders `c` at 1, 2, 4 ... spp (each from scratch) up to max_spp or the time budget, and
// measures each image against the reference.
std::vector<ConvergePoint> measure_config(const ConvergeOptions& o, const Setup& su, const ConvergeConfig& c,
                                          const std::vector<float>& ref, uint64_t max_spp) {
    RenderSettings rs = su.base;
    rs.integrator.light_strategy = c.strategy;
    rs.integrator.sampler = c.sampler;
    rs.integrator.roulette_depth = c.roulette_depth;
    if (c.max_bounces >= 0) rs.integrator.max_bounces = c.max_bounces;
    apply_adaptive(rs, c.adaptive);
    std::vector<ConvergePoint> pts;
    double spent = 0;
    for (uint64_t spp = 1; spp <= max_spp; spp *= 2) {
        rs.spp = spp;
        ConvergePoint p;
        p.spp = spp;
        const std::clock_t c0 = std::clock();
        const auto t0 = clock_type::now();
        FilmSnapshot snap = render_once(su, rs, &p.seconds);
        p.estimated_relmse = estimate_noise(snap).relmse;
        std::vector<float> img = snap.rgb;
        if (c.denoise) {
            DenoiseSettings ds;
            ds.median = c.median;
            img = denoise(snap, ds);
        }
        p.wall_seconds = std::chrono::duration<double>(clock_type::now() - t0).count();
        p.cpu_seconds = double(std::clock() - c0) / CLOCKS_PER_SEC;
        p.seconds = o.cpu_time ? p.cpu_seconds : p.wall_seconds;
        p.mean_spp = snap.mean_spp > 0 ? snap.mean_spp : double(spp);
        p.m = compare_images(img, ref, rs.width, rs.height);
        spent += p.seconds;
        pts.push_back(p);
        if (!o.quiet)
            std::fprintf(stderr, "%-10s %6llu spp  %8.3f s  relMSE %.4g  SSIM %.4f\n", c.name.c_str(),
                         static_cast<unsigned long long>(spp), p.seconds, p.m.relmse, p.m.ssim);
        // The next render takes about twice as long: stop if it would exceed the budget.
        if (spent + 2.0 * p.seconds > o.budget) break;
    }
    return pts;
}

}  // namespace

int run_converge(const ConvergeOptions& o) {
    auto usage = [](const std::string& m) {
        std::fprintf(stderr, "error: %s\nRun with --help for more information.\n", m.c_str());
        return kExitUsage;
    };
    if (!o.reference.empty() && o.reference_spp > 0) return usage("--reference and --reference-spp are exclusive");
    std::vector<ConvergeConfig> configs;
    if (auto e = select_configs(o, configs)) return usage(*e);
    auto desc = load_or_report(o.scene, o.quiet);
    if (!desc) return kExitFailure;
    Diagnostics diag;
    auto scene = RenderScene::bake(*desc, BakeOptions{}, diag);
    if (report(diag, o.quiet)) return kExitFailure;
    std::string cam_error;
    const auto [lo, hi] = scene->world_bounds();
    auto cam = choose_camera(*desc, "", lo, hi, &cam_error);
    if (!cam) return usage(cam_error);
    const double aspect = cam->aspect > 0.0 ? cam->aspect : 4.0 / 3.0;
    const int w = o.width;
    const int h = o.height > 0 ? o.height : std::max(1, static_cast<int>(std::lround(w / aspect)));

    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) {
        std::fprintf(stderr, "error: %s: %s\n", o.out.c_str(), ec.message().c_str());
        return kExitFailure;
    }
    Setup su{scene, Camera(*cam, w, h), {}};
    su.base.width = w;
    su.base.height = h;
    su.base.threads = o.threads;
    su.base.seed = o.seed;
    su.base.max_pass_spp = 1u << 30;  // one pass per render: the sample count is exact
    su.base.integrator.max_bounces = kUnlimitedBounces;

    const long long ref_spp = o.reference_spp > 0 ? o.reference_spp : 4096;
    std::vector<float> ref;
    std::string ref_note;
    if (auto err = reference_image(o, su, *desc, ref_spp, ref, ref_note)) {
        std::fprintf(stderr, "error: %s\n", err->c_str());
        return kExitFailure;
    }
    // Renders stop well below the reference's sample count, so its noise does not dominate.
    const uint64_t max_spp = std::max<uint64_t>(1, static_cast<uint64_t>(ref_spp) / 8);
    std::map<std::string, std::vector<ConvergePoint>> results;
    for (const ConvergeConfig& c : configs) results[c.name] = measure_config(o, su, c, ref, max_spp);
    if (auto err = write_converge_outputs(o, configs, results, w, h, ref_note)) {
        std::fprintf(stderr, "error: %s\n", err->c_str());
        return kExitFailure;
    }
    if (!o.quiet) std::printf("wrote %s/converge.csv, converge.md and plots\n", o.out.c_str());
    return kExitOk;
}

}  // namespace ptcr::cli
