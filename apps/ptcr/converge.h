#pragma once
// Internals of `ptcr converge` shared by cmd_converge.cpp and converge_report.cpp.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "commands.h"
#include "renderer/session/error_metrics.h"
#include "renderer/session/render_session.h"

namespace ptcr::cli {

struct ConvergeConfig {
    std::string name, group;  ///< the group names the plot it appears in (with "mis")
    LightStrategy strategy = LightStrategy::Mis;
    SamplerKind sampler = SamplerKind::Sobol;
    int max_bounces = -1;  ///< -1: unlimited (Russian roulette only)
    int roulette_depth = IntegratorSettings{}.roulette_depth;
    bool denoise = false;
    float median = 0.0f;  ///< with denoise: the 3x3 median blend applied first
    bool adaptive = false;
};

struct ConvergePoint {
    uint64_t spp = 0;
    double mean_spp = 0;
    double seconds = 0;           ///< the time plotted: wall or (--cpu-time) process CPU seconds
    double wall_seconds = 0;      ///< wall time of the render from scratch (+ AOVs and denoising)
    double cpu_seconds = 0;       ///< CPU time of all threads over the same span
    double estimated_relmse = 0;  ///< the renderer's own estimate (before denoising)
    ErrorMetrics m;
};

const std::vector<ConvergeConfig>& converge_configs();

/// Seconds at which the relMSE first reaches `target`, interpolated in log-log between the
/// points around the crossing; -1 when never reached.
double time_to_reach(const std::vector<ConvergePoint>& pts, double target);
/// relMSE at `seconds`, interpolated in log-log; -1 outside the measured range.
double error_at_time(const std::vector<ConvergePoint>& pts, double seconds);

inline void apply_adaptive(RenderSettings& rs, bool on) {
    rs.adaptive.enabled = on;
    if (on) rs.max_pass_spp = 64;  // adaptive passes re-plan after each pass
}

/// converge.csv, converge.md and the plots (converge-GROUP.png) in o.out.
Failure write_converge_outputs(const ConvergeOptions& o, const std::vector<ConvergeConfig>& configs,
                                                  const std::map<std::string, std::vector<ConvergePoint>>& results,
                                                  int width, int height, const std::string& reference_note);

}  // namespace ptcr::cli
