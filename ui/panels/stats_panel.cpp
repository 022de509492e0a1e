// The Statistics panel (ui/panels/view_panels.h), with the noise-against-time plot.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "renderer/session/error_metrics.h"
#include "ui/panels/view_panels.h"

namespace ptcr::ui {

namespace {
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

// The noise estimate and what the target costs: error ∝ 1/sqrt(time).
void noise_line(const RenderStats& s, double target_noise) {
    if (s.relative_error > 0.0) ImGui::Text("Noise %.2f %%", 100.0 * s.relative_error);
    else ImGui::Text("Noise: after 2 spp");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Relative standard error from the film's per-pixel variance, RMS over pixels\n"
                          "(as ptcr render --noise-target). It falls as 1/sqrt(time).");
    ImGui::SameLine();
    char more[32], total[32];
    if (target_noise > 0.0 && s.relative_error > 0.0 && s.spp >= 2) {
        const double rest = predicted_seconds_to_noise(s.relative_error, target_noise, s.seconds);
        if (rest <= 0.0) {
            ImGui::TextColored(ImVec4(0.5f, 1, 0.5f, 1), " target %.3g %% reached", 100.0 * target_noise);
        } else {
            format_seconds(more, sizeof more, rest);
            format_seconds(total, sizeof total, s.seconds + rest);
            ImGui::Text(" %.3g %%: ~%s more", 100.0 * target_noise, more);
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("Predicted time to the target: ~%s in all, %s more.", total, more);
        }
    } else if (s.relative_error > 0.0 && s.seconds > 0.0) {
        // Without a target: what one more digit costs (100x the time).
        format_seconds(more, sizeof more, s.seconds * 100.0);
        ImGui::TextDisabled(" 10x less: ~%s", more);
    } else {
        ImGui::NewLine();
    }
}
}  // namespace

void stats_panel(const StatsInputs& in, const FrameTimes& times, bool* open) {
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 330, io.DisplaySize.y - 296), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(320, 286), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Statistics", open)) {
        ImGui::End();
        return;
    }
    const RenderStats& s = in.render;
    const float frame = times.mean(times.frame_ms), work = times.mean(times.work_ms);
    ImGui::Text("UI %.0f fps, %.1f ms (work %.1f, max %.0f)", double(frame > 0 ? 1000.0f / frame : 0.0f),
                double(frame), double(work), double(times.max(times.work_ms)));
    ImGui::Separator();
    ImGui::Text("%d x %d%s: %llu spp, %llu passes", s.width, s.height, in.shown_preview ? " (preview)" : "",
                static_cast<unsigned long long>(s.spp), static_cast<unsigned long long>(s.passes));
    ImGui::Text("%.2f Mrays/s, elapsed %.1f s,", s.mrays_per_s, s.seconds);
    ImGui::SameLine();
    if (s.invalid_samples)
        ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%llu invalid", static_cast<unsigned long long>(s.invalid_samples));
    else
        ImGui::Text("0 invalid");
    noise_line(s, in.target_noise);
    noise_plot(in.noise, in.target_noise);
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
    if (in.baked) ImGui::Text("%zu triangles, %zu spheres, %zu lights", in.baked->triangles, in.baked->spheres, in.baked->lights);
    ImGui::End();
}

}  // namespace ptcr::ui
