// The outputs of `ptcr converge`: a CSV of every measurement, log-log plots of relMSE against
// time per group of configurations, and a markdown summary.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "converge.h"
#include "plot.h"

namespace ptcr::cli {

namespace {
std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}
std::string seconds_or_not(double t) { return t < 0 ? "not reached" : fmt("%.3g s", t); }
}  // namespace

Failure write_converge_outputs(const ConvergeOptions& o, const std::vector<ConvergeConfig>& configs,
                                                  const std::map<std::string, std::vector<ConvergePoint>>& results,
                                                  int width, int height, const std::string& reference_note) {
    namespace fs = std::filesystem;
    const fs::path dir(o.out);
    {
        std::ofstream csv(dir / "converge.csv");
        csv << "config,group,spp,mean_spp,seconds,rmse,relmse,mrae,ssim,estimated_relmse,wall_seconds,cpu_seconds\n";
        for (const auto& c : configs)
            for (const ConvergePoint& p : results.at(c.name)) {
                char line[400];
                std::snprintf(line, sizeof line, "%s,%s,%llu,%.3f,%.6f,%.6g,%.6g,%.6g,%.6f,%.6g,%.6f,%.6f\n", c.name.c_str(),
                              c.group.c_str(), static_cast<unsigned long long>(p.spp), p.mean_spp, p.seconds,
                              p.m.rmse, p.m.relmse, p.m.mrae, p.m.ssim, p.estimated_relmse, p.wall_seconds, p.cpu_seconds);
                csv << line;
            }
        if (!csv) return (dir / "converge.csv").string() + ": cannot write";
    }
    // Plots: each group against the baseline "mis" (when it was measured).
    std::vector<std::string> groups;
    for (const auto& c : configs)
        if (std::find(groups.begin(), groups.end(), c.group) == groups.end()) groups.push_back(c.group);
    std::vector<std::string> plot_files;
    for (const std::string& g : groups) {
        PlotSpec spec;
        spec.title = "relMSE vs time: " + g + "  (" + o.scene + ")";
        spec.x_label = o.cpu_time ? "CPU seconds" : "seconds";
        spec.y_label = "relMSE";
        auto add = [&](const ConvergeConfig& c) {
            PlotSeries s{c.name, {}, {}};
            for (const ConvergePoint& p : results.at(c.name)) s.x.push_back(p.seconds), s.y.push_back(p.m.relmse);
            spec.series.push_back(std::move(s));
        };
        if (g != "strategy" && results.count("mis"))
            for (const auto& c : configs)
                if (c.name == "mis") add(c);
        for (const auto& c : configs)
            if (c.group == g) add(c);
        std::string file = "converge-" + g + ".png";
        if (auto err = write_loglog_plot(spec, (dir / file).string())) return file + ": " + *err;
        plot_files.push_back(file);
    }

    // Equal-time comparison at the shortest of the configurations' total times.
    double t_eq = 1e300, t_first = 0;
    for (const auto& c : configs) {
        const auto& pts = results.at(c.name);
        if (pts.empty()) continue;
        t_eq = std::min(t_eq, pts.back().seconds);
        t_first = std::max(t_first, pts.front().seconds);
    }
    const bool have_eq = t_eq < 1e300 && t_eq >= t_first && results.count("mis") && !results.at("mis").empty();
    const double mis_eq = have_eq ? error_at_time(results.at("mis"), t_eq) : -1;

    std::ofstream md(dir / "converge.md");
    md << "# Error against time: `" << o.scene << "`\n\n";
    md << width << "x" << height << " pixels; reference: " << reference_note << "; budget " << o.budget
       << " s per configuration; renders at 1, 2, 4, ... samples per pixel, each from scratch, timed "
       << (o.cpu_time ? "in CPU seconds of all threads (`--cpu-time`)" : "in wall-clock seconds")
       << " without scene loading; denoising includes the filter (its guides come from the film: no extra pass).\n\n";
    md << "relMSE is the mean of (x - r)^2 / (r^2 + 0.01) over pixels and channels; efficiency is "
          "1 / (relMSE x seconds) at the last render (higher is better); the times to reach a relMSE "
          "are interpolated in log-log between renders.";
    if (have_eq) md << " The equal-time column compares relMSE at " << fmt("%.3g", t_eq) << " s with `mis`.";
    md << "\n\n| configuration | last spp | seconds | relMSE | RMSE | MRAE | SSIM | to relMSE 1e-2 | to relMSE 1e-3 | efficiency | equal-time relMSE / mis |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : configs) {
        const auto& pts = results.at(c.name);
        if (pts.empty()) continue;
        const ConvergePoint& last = pts.back();
        md << "| " << c.name << " | " << (c.adaptive ? fmt("%.1f (mean)", last.mean_spp) : std::to_string(last.spp))
           << " | " << fmt("%.3g", last.seconds) << " | " << fmt("%.3g", last.m.relmse) << " | "
           << fmt("%.3g", last.m.rmse) << " | " << fmt("%.3g", last.m.mrae) << " | " << fmt("%.4f", last.m.ssim)
           << " | " << seconds_or_not(time_to_reach(pts, 1e-2)) << " | " << seconds_or_not(time_to_reach(pts, 1e-3))
           << " | " << fmt("%.3g", 1.0 / std::max(1e-300, last.m.relmse * last.seconds)) << " | ";
        const double e = have_eq ? error_at_time(pts, t_eq) : -1;
        md << (e > 0 && mis_eq > 0 ? fmt("%.2f", e / mis_eq) : std::string("-")) << " |\n";
    }
    md << "\n";
    for (const std::string& f : plot_files) md << "![" << f << "](" << f << ")\n\n";
    md << "The measurements are in `converge.csv`.\n";
    if (!md) return (dir / "converge.md").string() + ": cannot write";
    return std::nullopt;
}

}  // namespace ptcr::cli
