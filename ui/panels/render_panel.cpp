// The Render panel (ui/panels/view_panels.h).
#include <imgui.h>

#include <algorithm>

#include "ui/panels/view_panels.h"

namespace ptcr::ui {

namespace {
const char* kDebugViews[] = {"Beauty (path traced)", "Shading normal", "UV", "Front / back face",
                             "Depth", "BVH cost (heat map)", "Wireframe", "Albedo", "One bounce only"};
const char* kSamplers[] = {"Independent (random)", "Sobol (low discrepancy)"};

// Pause, sampling, limits, bounces, sampler and view.
void sampling_section(ViewState& view) {
    ViewRenderSettings& rs = view.rs;
    ImGui::Checkbox("Pause (P)", &view.paused);
    ImGui::SameLine(160);
    ImGui::Checkbox("Adaptive sampling", &rs.adaptive);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("After 8 uniform spp, spend samples where the relative variance is high.");
    int pass = static_cast<int>(rs.max_pass_spp);
    if (ImGui::SliderInt("Samples / pass", &pass, 1, 256, "%d", ImGuiSliderFlags_Logarithmic))
        rs.max_pass_spp = static_cast<uint32_t>(std::max(1, pass));
    int max_spp = static_cast<int>(std::min<uint64_t>(rs.max_spp, 1u << 30));
    if (ImGui::InputInt("Max spp (0: none)", &max_spp, 16, 256)) rs.max_spp = static_cast<uint64_t>(std::max(0, max_spp));
    float secs = static_cast<float>(rs.max_seconds);
    if (ImGui::InputFloat("Max s (0: none)", &secs, 1.0f, 10.0f, "%.0f"))
        rs.max_seconds = std::max(0.0, static_cast<double>(secs));
    float noise_pct = static_cast<float>(100.0 * rs.target_noise);
    if (ImGui::InputFloat("Stop at noise %", &noise_pct, 0.5f, 5.0f, "%.2f"))
        rs.target_noise = std::clamp(static_cast<double>(noise_pct), 0.0, 1000.0) / 100.0;
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("0: off. Render until the noise estimate is at most this, or the spp or time limit.\n"
                          "Changing a limit (or pausing) continues the same image.");
    ImGui::SliderInt("Bounces", &rs.integrator.max_bounces, 0, 64);
    ImGui::SliderInt("Roulette after", &rs.integrator.roulette_depth, -1, 16, rs.integrator.roulette_depth < 0 ? "off" : "%d");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Scattering events before Russian roulette may end a path (unbiased either way).\n"
                          "Off: paths end only at the bounce limit.");
    ImGui::SliderFloat("Clamp direct", &rs.integrator.clamp_direct, 0.0f, 100.0f,
                       rs.integrator.clamp_direct > 0.0f ? "%.2f (biased)" : "off", ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Biased firefly control: no direct-light contribution brighter than this.\n"
                          "0: off (the default; the image then converges to the true one).");
    ImGui::SliderFloat("Clamp indirect", &rs.integrator.clamp_indirect, 0.0f, 100.0f,
                       rs.integrator.clamp_indirect > 0.0f ? "%.2f (biased)" : "off", ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Biased firefly control: no contribution of light that bounced twice or more\n"
                          "brighter than this. 0: off (the default).");
    int sampler = static_cast<int>(rs.integrator.sampler);
    if (ImGui::Combo("Sampler", &sampler, kSamplers, IM_ARRAYSIZE(kSamplers)))
        rs.integrator.sampler = static_cast<SamplerKind>(sampler);
    int debug = static_cast<int>(rs.integrator.debug_view);
    if (ImGui::Combo("View", &debug, kDebugViews, IM_ARRAYSIZE(kDebugViews)))
        rs.integrator.debug_view = static_cast<DebugView>(debug);
    if (rs.integrator.debug_view == DebugView::Bounce) ImGui::SliderInt("Bounce", &rs.integrator.debug_bounce, 0, 16);
}

// Threads, resolution scale, frame-rate cap, seed, BVH and preview size.
void advanced_section(ViewState& view) {
    ViewRenderSettings& rs = view.rs;
    ImGui::SliderInt("Threads (0: all)", &rs.threads, 0, 64);
    ImGui::SliderFloat("Resolution scale", &view.resolution_scale, 0.1f, 2.0f, "%.2f");
    ImGui::SliderInt("Frame-rate cap", &view.fps_cap, 0, 240, view.fps_cap == 0 ? "none" : "%d fps");
    int seed = static_cast<int>(rs.seed);
    if (ImGui::InputInt("Seed", &seed)) rs.seed = static_cast<uint64_t>(std::max(0, seed));
    ImGui::Checkbox("Use the BVH", &rs.use_bvh);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Off: every ray tests every primitive (brute force). Compare Mrays/s.");
    ImGui::SliderInt("Preview 1/N size", &rs.preview_divisor, 1, 16);
}
}  // namespace

RenderChange render_panel(ViewState& view) {
    const ViewState before = view;
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 330, 26), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(320, 0), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Render", &view.panels.render)) {
        ImGui::End();
        return RenderChange::None;
    }
    ImGui::PushItemWidth(150);
    sampling_section(view);
    if (ImGui::CollapsingHeader("Threads, resolution, seed, BVH")) advanced_section(view);
    ImGui::PopItemWidth();
    ImGui::End();
    return render_change(before, view);
}

}  // namespace ptcr::ui
