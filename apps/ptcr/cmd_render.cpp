// `ptcr render SCENE`: headless progressive rendering to PNG / EXR / PFM.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_common.h"
#include "commands.h"
#include "progress.h"
#include "renderer/integrator/aov.h"
#include "renderer/session/denoise.h"
#include "renderer/session/error_metrics.h"
#include "renderer/image/image_io.h"
#include "renderer/scene/render_scene.h"
#include "renderer/session/render_session.h"

namespace ptcr::cli {

namespace {
constexpr int kMaxSide = 16384;
constexpr long long kMaxPixels = 64ll * 1024 * 1024;

// Writes OUTPUT.albedo.exr, .normal.exr, .depth.exr and .position.exr next to the image: the
// guides the film accumulated from the render's own camera paths.
// Positions are written in world space (the film holds them in render space).
Failure write_aov_images(const FilmSnapshot& snap, const std::string& output, const Vec3d& render_origin) {
    const AovImages& a = snap.guide_images();
    std::filesystem::path base(output);
    base.replace_extension();
    auto write = [&](const char* name, const std::vector<float>& data, int comps) -> std::optional<std::string> {
        Image img = Image::rgb(a.width, a.height);
        for (size_t i = 0; i < img.f32.size() / 3; ++i)
            for (size_t c = 0; c < 3; ++c) {
                float v = data[comps == 3 ? 3 * i + c : i];
                if (&data == &a.position) v = static_cast<float>(double(v) + render_origin[static_cast<int>(c)]);
                img.f32[3 * i + c] = v;
            }
        std::string path = base.string() + "." + name + ".exr";
        if (auto err = write_image(path, img, DisplaySettings{})) return path + ": " + *err;
        return std::nullopt;
    };
    for (auto [name, data, comps] : {std::tuple{"albedo", &a.albedo, 3}, std::tuple{"normal", &a.normal, 3},
                                     std::tuple{"depth", &a.depth, 1}, std::tuple{"position", &a.position, 3}})
        if (auto err = write(name, *data, comps)) return err;
    return std::nullopt;
}
}  // namespace

void add_render_command(CLI::App& app, RenderOptions& o) {
    CLI::App* cmd = app.add_subcommand("render", "Render a scene to an image file, headless");
    cmd->add_option("scene", o.scene, "Scene file or builtin:NAME (see `ptcr scenes`)")->required();
    cmd->add_option("-o,--output", o.output,
                    "Output image: .png (exposed, tone mapped, sRGB 8-bit), .exr or .pfm (linear "
                    "float radiance). Default: SCENE-NAME.png");
    cmd->add_option("--spp", o.spp, "Samples per pixel (default 64; with --time only, unlimited)");
    cmd->add_option("--time", o.time, "Stop after this many seconds (at a pass boundary)");
    cmd->add_option("--width", o.width, "Image width in pixels");
    cmd->add_option("--height", o.height, "Image height in pixels (default 720, or 960x720)");
    cmd->add_option("--seed", o.seed, "Random seed (same seed and spp: bit-identical image)");
    cmd->add_option("--threads", o.threads, "Worker threads (default: all cores)");
    cmd->add_option("--max-bounces", o.max_bounces,
                    "Maximum scattering events per path (0: emitters only, 1: direct light)");
    cmd->add_option("--roulette-depth", o.roulette_depth,
                    "Scattering events before Russian roulette may end a path (default: the scene's, else 5; "
                    "-1: no roulette, paths end at --max-bounces)");
    cmd->add_option("--clamp-direct", o.clamp_direct,
                    "Biased firefly clamp: scale each direct-light contribution down to at most this (0: off, the default)");
    cmd->add_option("--clamp-indirect", o.clamp_indirect,
                    "Biased firefly clamp for light that bounced twice or more (0: off, the default)");
    cmd->add_option("--sampler", o.sampler, "Sampler: sobol (Owen-scrambled, the default) or independent; default: the scene's")
        ->check(CLI::IsMember({"independent", "sobol"}));
    cmd->add_option("--debug-view", o.debug_view,
                    "Render a debug view instead: normals, uv, front-back, depth, bvh-cost, wireframe, albedo")
        ->check(CLI::IsMember({"normals", "uv", "front-back", "depth", "bvh-cost", "wireframe", "albedo"}));
    cmd->add_flag("--aov", o.aov, "Also write OUTPUT.albedo.exr, .normal.exr, .depth.exr and .position.exr");
    cmd->add_option("--scene", o.gltf_scene, "glTF: index of the scene to load (default: the file's default)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--camera", o.camera, "Camera by name or index (default: the scene's first)");
    cmd->add_option("--background", o.background,
                    "R,G,B: replace the background with a constant environment of this radiance");
    cmd->add_option("--stats", o.stats, "Write render statistics as JSON to this file");
    cmd->add_flag("-q,--quiet", o.quiet, "No progress bar or summary");
    cmd->add_option("--exposure", o.exposure, "Exposure in EV for PNG output (default 0)");
    cmd->add_option("--tonemap", o.tonemap, "PNG tone mapping: none, reinhard, aces, neutral (default), agx");
    cmd->add_flag("--no-bvh", o.no_bvh, "Brute-force every primitive (to measure what the BVH buys)");
    cmd->add_option("--flatten", o.flatten,
                    "Copy small mesh objects (up to 32768 triangles each) into one world-space BVH, smallest first, "
                    "up to this many triangles in all (default 262144; 0: every mesh object is an instance, to "
                    "measure what flattening buys)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--denoise", o.denoise, "Denoise (à-trous wavelet guided by albedo, normal, depth); "
                  "the raw image also goes to OUTPUT.raw.exr");
    cmd->add_option("--denoise-iterations", o.denoise_iterations, "À-trous levels (default 5)")->check(CLI::Range(1, 10));
    cmd->add_option("--denoise-median", o.denoise_median,
                    "With --denoise: blend of a 3x3 median applied first against fireflies (0-1, default 0)")
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--light-strategy", o.light_strategy,
                    "Direct light: mis (default), bsdf (BSDF sampling only), nee (light sampling only), "
                    "mixture (balance heuristic)")
        ->check(CLI::IsMember({"mis", "bsdf", "nee", "mixture"}));
    cmd->add_option("--noise-target", o.noise_target,
                    "Stop once the estimated relative noise is at most this (e.g. 0.01 for 1%), or at --time/--spp")
        ->check(CLI::Range(1e-6, 10.0));
    cmd->add_flag("--adaptive", o.adaptive, "Adaptive sampling: more samples where the relative variance is high");
    add_light_options(cmd, o);
}

namespace {
// --denoise: the raw image goes to OUTPUT.raw.exr, the denoised one replaces it.
Failure denoise_output(const FilmSnapshot& snap, const RenderOptions& o, const std::string& output, Image& img) {
    std::filesystem::path raw(output);
    raw.replace_extension(".raw.exr");
    if (auto err = write_image(raw.string(), img)) return raw.string() + ": " + *err;
    DenoiseSettings ds;
    ds.iterations = o.denoise_iterations;
    ds.median = static_cast<float>(o.denoise_median);
    img.f32 = denoise(snap, ds);
    return std::nullopt;
}
// The numeric options' ranges; the message for the first one out of range.
Failure check_numbers(const RenderOptions& o) {
    if (o.spp == 0 || o.spp < -1 || o.spp > 1000000000ll) return "--spp must be between 1 and 1e9";
    if (o.time < 0.0 || !std::isfinite(o.time) || o.time > 1e7) return "--time must be a positive number of seconds";
    if (o.width < 0 || o.width > kMaxSide || o.height < 0 || o.height > kMaxSide)
        return "--width and --height must be between 1 and " + std::to_string(kMaxSide);
    if (o.threads < 0 || o.threads > 4096) return "--threads must be between 0 (all) and 4096";
    if (o.max_bounces < -1 || o.max_bounces > 100000) return "--max-bounces must be between 0 and 100000";
    if (o.roulette_depth < -2 || o.roulette_depth > 100000)
        return "--roulette-depth must be -1 (off) or between 0 and 100000";
    if (!std::isfinite(o.exposure) || std::fabs(o.exposure) > 100) return "--exposure must be between -100 and 100 EV";
    for (float c : {o.clamp_direct, o.clamp_indirect})
        if (!(c >= 0.0f) || !std::isfinite(c)) return "--clamp-direct and --clamp-indirect must be 0 (off) or a positive radiance";
    return std::nullopt;
}

// Image size: explicit values win; otherwise the scene's, else 720 high and the camera's aspect
// (or 4:3); clamped to kMaxSide.
std::pair<int, int> image_size(const RenderOptions& o, const SceneDesc& desc, const CameraDesc& cam) {
    double aspect = cam.aspect > 0.0 ? cam.aspect : 4.0 / 3.0;
    int w = o.width, h = o.height;
    if (w == 0 && h == 0) {
        h = desc.settings.height > 0 ? desc.settings.height : 720;
        w = desc.settings.width > 0 ? desc.settings.width : static_cast<int>(std::lround(h * aspect));
    } else if (w == 0) {
        w = static_cast<int>(std::lround(h * aspect));
    } else if (h == 0) {
        h = static_cast<int>(std::lround(w / aspect));
    }
    return {std::clamp(w, 1, kMaxSide), std::clamp(h, 1, kMaxSide)};
}

// The session's settings from the options, falling back on the scene's render settings.
RenderSettings render_settings(const RenderOptions& o, const SceneDesc& desc, int w, int h) {
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    if (o.spp > 0) rs.spp = static_cast<uint64_t>(o.spp);
    else rs.spp = o.time > 0.0 ? 0 : static_cast<uint64_t>(desc.settings.spp > 0 ? desc.settings.spp : 64);
    rs.time_limit = o.time;
    rs.seed = o.seed;
    rs.threads = o.threads;
    rs.integrator.max_bounces = o.max_bounces >= 0 ? o.max_bounces : desc.settings.max_bounces;
    rs.integrator.roulette_depth = o.roulette_depth >= -1 ? o.roulette_depth : desc.settings.roulette_depth;
    rs.integrator.clamp_direct = o.clamp_direct;
    rs.integrator.clamp_indirect = o.clamp_indirect;
    static const std::pair<const char*, DebugView> kViews[] = {
        {"normals", DebugView::ShadingNormal}, {"uv", DebugView::Uv}, {"front-back", DebugView::FrontBack},
        {"depth", DebugView::Depth}, {"bvh-cost", DebugView::BvhCost}, {"wireframe", DebugView::Wireframe},
        {"albedo", DebugView::Albedo}};
    for (const auto& [name, view] : kViews)
        if (o.debug_view == name) rs.integrator.debug_view = view;
    rs.integrator.sampler = o.sampler.empty() ? desc.settings.sampler
                            : o.sampler == "sobol" ? SamplerKind::Sobol : SamplerKind::Independent;

    rs.noise_target = o.noise_target;
    rs.integrator.light_strategy = o.light_strategy == "bsdf"      ? LightStrategy::BsdfOnly
                                   : o.light_strategy == "nee"     ? LightStrategy::NeeOnly
                                   : o.light_strategy == "mixture" ? LightStrategy::Mixture
                                                                   : LightStrategy::Mis;
    rs.adaptive.enabled = o.adaptive;
    if (o.noise_target > 0.0 && o.spp <= 0) rs.spp = 0;  // the noise target (or --time) stops it
    return rs;
}

// Runs the session to its end, with a progress bar on a terminal.
void run_with_progress(RenderSession& session, const RenderSettings& rs, const RenderOptions& o) {
    const bool show_progress = !o.quiet && stderr_is_terminal();
    session.start();
    while (session.running()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        if (!show_progress) continue;
        RenderProgress p = session.progress();
        double total_samples = static_cast<double>(rs.spp) * rs.width * rs.height;
        double frac = rs.spp > 0 ? static_cast<double>(p.pixel_samples) / total_samples : 0.0;
        if (o.time > 0.0) frac = std::max(frac, p.seconds / o.time);
        double mrays = p.seconds > 0 ? static_cast<double>(p.rays) / p.seconds * 1e-6 : 0.0;
        double eta = frac > 0 ? p.seconds * (1.0 - frac) / frac : -1.0;
        draw_progress(frac, p.spp_done, rs.spp, mrays, eta);
    }
    session.wait();
    if (show_progress) finish_progress();
}

// --stats: the render's figures as JSON, written through a temporary file and a rename.
Failure write_stats(const RenderOptions& o, const std::string& output, const RenderScene& scene,
                                       const Camera& camera, const RenderSession& session, const RenderSettings& rs,
                                       double bake_seconds, bool use_bvh) {
    const RenderProgress p = session.progress();
    const FilmSnapshot snap = session.snapshot();
    auto effects = scene.effects().names();
    if (camera.has_depth_of_field()) effects.push_back("depth_of_field");
    nlohmann::json j;
    j["scene"] = o.scene;
    j["output"] = output;
    j["width"] = rs.width;
    j["height"] = rs.height;
    j["spp"] = snap.min_spp;
    j["passes"] = p.passes;
    j["mean_spp"] = snap.mean_spp;
    j["estimated_rel_noise"] = estimate_noise(snap).rel_noise;
    j["denoised"] = o.denoise;
    j["seconds"] = p.seconds;
    j["bake_seconds"] = bake_seconds;
    j["bvh_build_seconds"] = scene.bvh_build_seconds();
    j["rays"] = p.rays;
    j["mrays_per_s"] = p.seconds > 0 ? static_cast<double>(p.rays) / p.seconds * 1e-6 : 0.0;
    j["invalid_samples"] = p.invalid_samples;
    j["invalid_sample_list"] = nlohmann::json::array();
    for (const InvalidSample& s : session.invalid_samples())
        j["invalid_sample_list"].push_back({{"x", s.x}, {"y", s.y}, {"sample", s.sample}});
    j["effects"] = effects;
    j["seed"] = rs.seed;
    j["threads"] = rs.threads > 0 ? rs.threads : static_cast<int>(std::thread::hardware_concurrency());
    j["max_bounces"] = rs.integrator.max_bounces;
    j["roulette_depth"] = rs.integrator.roulette_depth;
    j["clamp_direct"] = rs.integrator.clamp_direct;
    j["clamp_indirect"] = rs.integrator.clamp_indirect;
    j["triangles"] = scene.triangle_count();
    j["spheres"] = scene.sphere_count();
    j["lights"] = scene.lights().size();
    j["sky_bake_seconds"] = scene.lighting().sky_bake_seconds;
    j["bvh_nodes"] = scene.bvh_summary().nodes;
    j["instances"] = scene.bvh_summary().instances;
    j["bvh"] = use_bvh;
    std::string tmp = o.stats + ".tmp-ptcr";
    {
        std::ofstream f(tmp);
        f << j.dump(2) << "\n";
        if (!f) return o.stats + ": cannot write statistics";
    }
    std::error_code ec;
    std::filesystem::rename(tmp, o.stats, ec);
    if (ec) return o.stats + ": " + ec.message();
    return std::nullopt;
}
}  // namespace

int run_render(const RenderOptions& o) {
    auto usage = [](const std::string& m) {
        std::fprintf(stderr, "error: %s\nRun with --help for more information.\n", m.c_str());
        return kExitUsage;
    };
    // Validate the command line before any work.
    if (auto e = check_numbers(o)) return usage(*e);
    // Debug views show their values as they are; images are tone mapped.
    auto tonemap = parse_tonemap(!o.tonemap.empty() ? o.tonemap : o.debug_view.empty() ? "neutral" : "none");
    if (!tonemap) return usage("--tonemap must be one of none, reinhard, aces, neutral, agx");
    std::optional<Vec3> background;
    if (!o.background.empty()) {
        background = parse_rgb(o.background);
        if (!background) return usage("--background needs R,G,B: three non-negative numbers, e.g. 1,1,1");
    }
    if (auto e = check_light_options(o)) return usage(*e);
    std::string output = o.output;
    if (!output.empty() && !image_format_for(output))
        return usage("unknown output format '" + output + "' (use .png, .exr or .pfm)");

    auto desc = load_or_report(o.scene, o.quiet, LoadOptions{o.gltf_scene});
    if (!desc) return kExitFailure;
    if (output.empty()) output = (desc->name.empty() ? std::string("render") : desc->name) + ".png";

    BakeOptions bake;
    bake.background_override = background;
    bake.use_bvh = !o.no_bvh;
    if (o.flatten >= 0) bake.flatten_triangles = static_cast<size_t>(o.flatten);
    Diagnostics diag;
    apply_light_options(*desc, o, diag);
    auto t_bake = std::chrono::steady_clock::now();
    auto scene = RenderScene::bake(*desc, bake, diag);
    double bake_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_bake).count();
    if (report(diag, o.quiet)) return kExitFailure;

    std::string cam_error;
    const auto [lo, hi] = scene->world_bounds();
    auto cam = choose_camera(*desc, o.camera, lo, hi, &cam_error);
    if (!cam) return usage(cam_error);

    const auto [w, h] = image_size(o, *desc, *cam);
    if (static_cast<long long>(w) * h > kMaxPixels) return usage("image too large (at most 64 Mpixels)");
    const RenderSettings rs = render_settings(o, *desc, w, h);

    Camera camera(*cam, w, h);
    RenderSession session(scene, camera, rs);
    run_with_progress(session, rs, o);

    RenderProgress p = session.progress();
    FilmSnapshot snap = session.snapshot();
    Image img = Image::rgb(snap.width, snap.height, snap.rgb);
    DisplaySettings display;
    display.exposure_ev = static_cast<float>(o.exposure);
    display.tonemap = *tonemap;
    if (img.width == 0) {
        std::fprintf(stderr, "error: %s: no samples were rendered\n", o.scene.c_str());
        return kExitFailure;
    }
    if (o.denoise)
        if (auto err = denoise_output(snap, o, output, img)) {
            std::fprintf(stderr, "error: %s\n", err->c_str());
            return kExitFailure;
        }
    if (auto err = write_image(output, img, display)) {
        std::fprintf(stderr, "error: %s: %s\n", output.c_str(), err->c_str());
        return kExitFailure;
    }
    if (o.aov) {
        if (auto err = write_aov_images(snap, output, scene->render_origin())) {
            std::fprintf(stderr, "error: %s\n", err->c_str());
            return kExitFailure;
        }
    }
    const double mrays = p.seconds > 0 ? static_cast<double>(p.rays) / p.seconds * 1e-6 : 0.0;
    if (!o.stats.empty())
        if (auto err = write_stats(o, output, *scene, camera, session, rs, bake_seconds, bake.use_bvh)) {
            std::fprintf(stderr, "error: %s\n", err->c_str());
            return kExitFailure;
        }
    if (!o.quiet) {
        std::printf("wrote %s  (%dx%d, %llu spp, %.2f s, %.2f Mrays/s", output.c_str(), w, h,
                    static_cast<unsigned long long>(snap.min_spp), p.seconds, mrays);
        if (o.noise_target > 0.0) std::printf(", noise %.3g%%", 100.0 * estimate_noise(snap).rel_noise);
        if (p.invalid_samples) std::printf(", %llu INVALID samples", static_cast<unsigned long long>(p.invalid_samples));
        std::printf(")\n");
    }
    if (p.invalid_samples)
        std::fprintf(stderr, "warning: %llu samples were NaN or infinite and were recorded as black\n",
                     static_cast<unsigned long long>(p.invalid_samples));
    return kExitOk;
}

}  // namespace ptcr::cli
