// Panels: render settings, statistics (with the noise history plot) and the Display panel's
// denoise section.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "renderer/session/error_metrics.h"
#include "ui/app.h"

namespace ptcr::ui {

namespace {
const char* kDebugViews[] = {"Beauty (path traced)", "Shading normal", "UV", "Front / back face",
                             "Depth", "BVH cost (heat map)", "Wireframe", "Albedo", "One bounce only"};
const char* kSamplers[] = {"Independent (random)", "Sobol (low discrepancy)"};
const char* kDenoisers[] = {"Off", "A-trous (albedo, normal, depth)", "3x3 median"};

/// "12.3 s", "4 min 5 s", "2.1 h".
void format_seconds(char* buf, size_t n, double s) {
    if (!std::isfinite(s)) std::snprintf(buf, n, "never");
    else if (s < 60.0) std::snprintf(buf, n, "%.1f s", s);
    else if (s < 3600.0) std::snprintf(buf, n, "%d min %d s", int(s / 60.0), int(std::fmod(s, 60.0)));
    else std::snprintf(buf, n, "%.1f h", s / 3600.0);
}

/// Estimated error against time on log-log axes, with the target and the 1/sqrt(t)
/// extrapolation from the newest point to it.
void noise_plot(const std::vector<NoiseSample>& hist, double target) {
    std::vector<ImVec2> pts;  // (log10 t, log10 error)
    for (const NoiseSample& h : hist)
        if (h.seconds > 0.0 && h.error > 0.0) pts.emplace_back(float(std::log10(h.seconds)), float(std::log10(h.error)));
    const float w = std::max(120.0f, ImGui::GetContentRegionAvail().x), ht = 96.0f;
    const ImVec2 p0 = ImGui::GetCursorScreenPos(), p1(p0.x + w, p0.y + ht);
    ImGui::InvisibleButton("noise_plot", ImVec2(w, ht));
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, p1, IM_COL32(18, 18, 22, 255));
    dl->AddRect(p0, p1, IM_COL32(90, 90, 100, 255));
    if (pts.size() < 2) {
        dl->AddText(ImVec2(p0.x + 8, p0.y + 8), IM_COL32(160, 160, 160, 255), "noise against time: after 2 passes");
        return;
    }
    float x0 = pts.front().x, x1 = pts.back().x, y0 = pts.front().y, y1 = y0;
    for (const ImVec2& p : pts) y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    const float lt = target > 0.0 ? float(std::log10(target)) : 0.0f;
    ImVec2 goal = pts.back();  // where error ∝ 1/sqrt(t) reaches the target
    if (target > 0.0 && pts.back().y > lt) {
        goal = ImVec2(std::min(pts.back().x + 2.0f * (pts.back().y - lt), pts.back().x + 3.0f), lt);
        x1 = goal.x;
    }
    if (target > 0.0) y0 = std::min(y0, lt), y1 = std::max(y1, lt);
    if (x1 - x0 < 0.3f) x1 = x0 + 0.3f;
    if (y1 - y0 < 0.3f) y0 -= 0.15f, y1 += 0.15f;
    auto map = [&](ImVec2 p) {
        return ImVec2(p0.x + 6 + (p.x - x0) / (x1 - x0) * (w - 12), p1.y - 6 - (p.y - y0) / (y1 - y0) * (ht - 12));
    };
    char buf[48];
    // Decade lines with their values.
    for (int d = int(std::ceil(y0)); d <= int(std::floor(y1)); ++d) {
        const float y = map(ImVec2(x0, float(d))).y;
        dl->AddLine(ImVec2(p0.x, y), ImVec2(p1.x, y), IM_COL32(60, 60, 70, 255));
        std::snprintf(buf, sizeof buf, "%g %%", 100.0 * std::pow(10.0, d));
        dl->AddText(ImVec2(p0.x + 3, y - 14), IM_COL32(140, 140, 150, 255), buf);
    }
    for (int d = int(std::ceil(x0)); d <= int(std::floor(x1)); ++d) {
        const float x = map(ImVec2(float(d), y0)).x;
        dl->AddLine(ImVec2(x, p0.y), ImVec2(x, p1.y), IM_COL32(60, 60, 70, 255));
        std::snprintf(buf, sizeof buf, "%g s", std::pow(10.0, d));
        dl->AddText(ImVec2(x + 2, p1.y - 16), IM_COL32(140, 140, 150, 255), buf);
    }
    if (target > 0.0) {
        const float y = map(ImVec2(x0, lt)).y;
        dl->AddLine(ImVec2(p0.x, y), ImVec2(p1.x, y), IM_COL32(255, 170, 40, 200), 1.0f);
        if (goal.x > pts.back().x) dl->AddLine(map(pts.back()), map(goal), IM_COL32(170, 170, 170, 160), 1.0f);
    }
    std::vector<ImVec2> line;
    for (const ImVec2& p : pts) line.push_back(map(p));
    dl->AddPolyline(line.data(), int(line.size()), IM_COL32(110, 190, 255, 255), 0, 2.0f);
    if (ImGui::IsItemHovered()) {
        // The point nearest to the mouse in time.
        const float mx = ImGui::GetIO().MousePos.x;
        size_t best = 0;
        for (size_t i = 0; i < hist.size(); ++i)
            if (hist[i].seconds > 0.0 && hist[i].error > 0.0 &&
                std::fabs(map(ImVec2(float(std::log10(hist[i].seconds)), y0)).x - mx) <
                    std::fabs(map(ImVec2(float(std::log10(std::max(1e-9, hist[best].seconds))), y0)).x - mx))
                best = i;
        format_seconds(buf, sizeof buf, hist[best].seconds);
        ImGui::SetTooltip("%s, %.0f spp: noise %.2f %%", buf, hist[best].spp, 100.0 * hist[best].error);
    }
}
}  // namespace

void App::panel_render() {
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 330, 26), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(320, 0), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Render", &panels_.render)) {
        ImGui::End();
        return;
    }
    ImGui::PushItemWidth(150);
    ImGui::Checkbox("Pause (P)", &paused_);
    ImGui::SameLine(160);
    ImGui::Checkbox("Adaptive sampling", &rs_.adaptive);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("After 8 uniform spp, spend samples where the relative variance is high.");
    int pass = static_cast<int>(rs_.max_pass_spp);
    if (ImGui::SliderInt("Samples / pass", &pass, 1, 256, "%d", ImGuiSliderFlags_Logarithmic))
        rs_.max_pass_spp = static_cast<uint32_t>(std::max(1, pass));
    int max_spp = static_cast<int>(std::min<uint64_t>(rs_.max_spp, 1u << 30));
    if (ImGui::InputInt("Max spp (0: none)", &max_spp, 16, 256)) rs_.max_spp = static_cast<uint64_t>(std::max(0, max_spp));
    float secs = static_cast<float>(rs_.max_seconds);
    if (ImGui::InputFloat("Max s (0: none)", &secs, 1.0f, 10.0f, "%.0f"))
        rs_.max_seconds = std::max(0.0, static_cast<double>(secs));
    float noise_pct = static_cast<float>(100.0 * rs_.target_noise);
    if (ImGui::InputFloat("Stop at noise %", &noise_pct, 0.5f, 5.0f, "%.2f"))
        rs_.target_noise = std::clamp(static_cast<double>(noise_pct), 0.0, 1000.0) / 100.0;
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("0: off. Render until the noise estimate is at most this, or the spp or time limit.\n"
                          "Changing a limit (or pausing) continues the same image.");
    ImGui::SliderInt("Bounces", &rs_.integrator.max_bounces, 0, 64);
    int sampler = static_cast<int>(rs_.integrator.sampler);
    if (ImGui::Combo("Sampler", &sampler, kSamplers, IM_ARRAYSIZE(kSamplers)))
        rs_.integrator.sampler = static_cast<SamplerKind>(sampler);
    int view = static_cast<int>(rs_.integrator.debug_view);
    if (ImGui::Combo("View", &view, kDebugViews, IM_ARRAYSIZE(kDebugViews)))
        rs_.integrator.debug_view = static_cast<DebugView>(view);
    if (rs_.integrator.debug_view == DebugView::Bounce) ImGui::SliderInt("Bounce", &rs_.integrator.debug_bounce, 0, 16);
    if (!ImGui::CollapsingHeader("Threads, resolution, seed, BVH")) {
        ImGui::PopItemWidth();
        ImGui::End();
        return;
    }
    ImGui::SliderInt("Threads (0: all)", &rs_.threads, 0, 64);
    ImGui::SliderFloat("Resolution scale", &resolution_scale_, 0.1f, 2.0f, "%.2f");
    ImGui::SliderInt("Frame-rate cap", &fps_cap_, 0, 240, fps_cap_ == 0 ? "none" : "%d fps");
    int seed = static_cast<int>(rs_.seed);
    if (ImGui::InputInt("Seed", &seed)) rs_.seed = static_cast<uint64_t>(std::max(0, seed));
    ImGui::Checkbox("Use the BVH", &rs_.use_bvh);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Off: every ray tests every primitive (brute force). Compare Mrays/s.");
    ImGui::SliderInt("Preview 1/N size", &rs_.preview_divisor, 1, 16);
    ImGui::PopItemWidth();
    ImGui::End();
}

void App::panel_stats() {
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 330, io.DisplaySize.y - 296), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(320, 286), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Statistics", &panels_.stats)) {
        ImGui::End();
        return;
    }
    RenderStats s = ctrl_.stats();
    const float frame = times_.mean(times_.frame_ms), work = times_.mean(times_.work_ms);
    ImGui::Text("UI %.0f fps, %.1f ms (work %.1f, max %.0f)", double(frame > 0 ? 1000.0f / frame : 0.0f),
                double(frame), double(work), double(times_.max(times_.work_ms)));
    ImGui::Separator();
    ImGui::Text("%d x %d%s: %llu spp, %llu passes", s.width, s.height, shown_preview_ ? " (preview)" : "",
                static_cast<unsigned long long>(s.spp), static_cast<unsigned long long>(s.passes));
    ImGui::Text("%.2f Mrays/s, elapsed %.1f s,", s.mrays_per_s, s.seconds);
    ImGui::SameLine();
    if (s.invalid_samples)
        ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%llu invalid", static_cast<unsigned long long>(s.invalid_samples));
    else
        ImGui::Text("0 invalid");
    // The noise estimate and what the target costs: error ∝ 1/sqrt(time).
    if (s.relative_error > 0.0) ImGui::Text("Noise %.2f %%", 100.0 * s.relative_error);
    else ImGui::Text("Noise: after 2 spp");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Relative standard error from the film's per-pixel variance, RMS over pixels\n"
                          "(as ptcr render --noise-target). It falls as 1/sqrt(time).");
    ImGui::SameLine();
    char more[32], total[32];
    if (rs_.target_noise > 0.0 && s.relative_error > 0.0 && s.spp >= 2) {
        const double rest = predicted_seconds_to_noise(s.relative_error, rs_.target_noise, s.seconds);
        if (rest <= 0.0) {
            ImGui::TextColored(ImVec4(0.5f, 1, 0.5f, 1), " target %.3g %% reached", 100.0 * rs_.target_noise);
        } else {
            format_seconds(more, sizeof more, rest);
            format_seconds(total, sizeof total, s.seconds + rest);
            ImGui::Text(" %.3g %%: ~%s more", 100.0 * rs_.target_noise, more);
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("Predicted time to the target: ~%s in all, %s more.", total, more);
        }
    } else if (s.relative_error > 0.0 && s.seconds > 0.0) {
        // Without a target: what one more digit costs (100x the time).
        format_seconds(more, sizeof more, s.seconds * 100.0);
        ImGui::TextDisabled(" 10x less: ~%s", more);
    } else {
        ImGui::NewLine();
    }
    noise_plot(ctrl_.noise_history(), rs_.target_noise);
    if (s.denoised_spp > 0)
        ImGui::Text("Shown: denoised at %llu spp (%.0f ms)", static_cast<unsigned long long>(s.denoised_spp), 1e3 * s.denoise_seconds);
    else
        ImGui::Text("Shown: raw%s", s.denoising ? " (denoising...)" : "");
    if (s.finished && !s.paused)
        ImGui::Text("State: finished (%s)", stop_reason_name(s.stop_reason));
    else
        ImGui::Text("State: %s", s.baking ? "baking" : s.paused ? "paused" : s.rendering ? "rendering" : "starting the next stage");
    ImGui::Text("First image in %.0f ms, bake %.2f s%s", s.first_image_ms, s.last_bake_seconds,
                s.baking ? " (now)" : "");
    if (auto scene = ctrl_.baked_scene())
        ImGui::Text("%zu triangles, %zu spheres, %zu lights", scene->triangle_count(), scene->sphere_count(), scene->lights().size());
    ImGui::End();
}

// The Display panel's denoise section: applies to the accumulated image, never restarts it.
void App::panel_denoise() {
    ViewDenoiseSettings d = ctrl_.denoise_settings();
    int mode = static_cast<int>(d.mode);
    if (ImGui::Combo("Denoise", &mode, kDenoisers, IM_ARRAYSIZE(kDenoisers))) d.mode = static_cast<DenoiseMode>(mode);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Filters the accumulated image at 1, 2, 4... spp and when rendering stops;\n"
                          "never restarts rendering. The Statistics panel says which image is shown.");
    DenoiseSettings& p = d.params;
    if (d.mode == DenoiseMode::ATrous) ImGui::SliderInt("Iterations", &p.iterations, 1, 8);
    if (d.mode != DenoiseMode::Off) ImGui::SliderFloat("Strength", &p.strength, 0.0f, 1.0f, "%.2f");
    if (d.mode == DenoiseMode::ATrous && ImGui::TreeNode("Edge weights")) {
        ImGui::SliderFloat("Colour", &p.sigma_color, 0.25f, 32.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Luminance differences of about this many standard errors are smoothed.");
        ImGui::SliderFloat("Normal", &p.sigma_normal, 1.0f, 256.0f, "%.0f", ImGuiSliderFlags_Logarithmic);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Exponent of the normals' dot product: higher keeps creases sharper.");
        ImGui::SliderFloat("Depth", &p.sigma_depth, 0.05f, 20.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("In units of the local depth gradient: lower keeps silhouettes sharper.");
        ImGui::TreePop();
    }
    if (d.mode != DenoiseMode::Off && rs_.integrator.debug_view != DebugView::Beauty)
        ImGui::TextDisabled("Debug views are shown raw.");
    ctrl_.set_denoise(d);
}

}  // namespace ptcr::ui
