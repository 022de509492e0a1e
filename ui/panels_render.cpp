// Panels: render settings and statistics.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "ui/app.h"

namespace ptcr::ui {

namespace {
const char* kDebugViews[] = {"Beauty (path traced)", "Shading normal", "UV", "Front / back face",
                             "Depth", "BVH cost (heat map)", "Wireframe", "Albedo", "One bounce only"};
const char* kSamplers[] = {"Independent (random)", "Sobol (low discrepancy)"};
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
    int pass = static_cast<int>(rs_.max_pass_spp);
    if (ImGui::SliderInt("Samples / pass", &pass, 1, 256, "%d", ImGuiSliderFlags_Logarithmic))
        rs_.max_pass_spp = static_cast<uint32_t>(std::max(1, pass));
    int max_spp = static_cast<int>(std::min<uint64_t>(rs_.max_spp, 1u << 30));
    if (ImGui::InputInt("Max spp (0: none)", &max_spp, 16, 256)) rs_.max_spp = static_cast<uint64_t>(std::max(0, max_spp));
    float secs = static_cast<float>(rs_.max_seconds);
    if (ImGui::InputFloat("Max s (0: none)", &secs, 1.0f, 10.0f, "%.0f"))
        rs_.max_seconds = std::max(0.0, static_cast<double>(secs));
    ImGui::SliderInt("Bounces", &rs_.integrator.max_bounces, 0, 64);
    int sampler = static_cast<int>(rs_.integrator.sampler);
    if (ImGui::Combo("Sampler", &sampler, kSamplers, IM_ARRAYSIZE(kSamplers)))
        rs_.integrator.sampler = static_cast<SamplerKind>(sampler);
    int view = static_cast<int>(rs_.integrator.debug_view);
    if (ImGui::Combo("View", &view, kDebugViews, IM_ARRAYSIZE(kDebugViews)))
        rs_.integrator.debug_view = static_cast<DebugView>(view);
    if (rs_.integrator.debug_view == DebugView::Bounce) ImGui::SliderInt("Bounce", &rs_.integrator.debug_bounce, 0, 16);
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
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 330, 530), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(320, 0), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Statistics", &panels_.stats)) {
        ImGui::End();
        return;
    }
    RenderStats s = ctrl_.stats();
    const float frame = times_.mean(times_.frame_ms), work = times_.mean(times_.work_ms);
    ImGui::Text("UI: %.1f fps, frame %.2f ms", double(frame > 0 ? 1000.0f / frame : 0.0f), double(frame));
    ImGui::Text("UI work %.2f ms (max %.2f ms)", double(work), double(times_.max(times_.work_ms)));
    ImGui::Separator();
    ImGui::Text("Image %d x %d%s", s.width, s.height, shown_preview_ ? "  (preview)" : "");
    ImGui::Text("%llu spp, %llu passes", static_cast<unsigned long long>(s.spp), static_cast<unsigned long long>(s.passes));
    ImGui::Text("%.2f Mrays/s", s.mrays_per_s);
    ImGui::Text("Elapsed %.1f s", s.seconds);
    ImGui::Text("Noise (rel. std. error) %.2f %%", 100.0 * s.relative_error);
    if (s.invalid_samples) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "Invalid samples: %llu", static_cast<unsigned long long>(s.invalid_samples));
    else ImGui::Text("Invalid samples: 0");
    ImGui::Text("First image after a change: %.1f ms", s.first_image_ms);
    ImGui::Text("Last bake %.2f s%s", s.last_bake_seconds, s.baking ? "  (baking now)" : "");
    ImGui::Text("State: %s", s.baking ? "baking" : s.paused ? "paused" : s.finished ? "finished" : s.rendering ? "rendering" : "starting the next stage");
    if (auto scene = ctrl_.baked_scene())
        ImGui::Text("%zu triangles, %zu spheres, %zu lights", scene->triangle_count(), scene->sphere_count(), scene->lights().size());
    ImGui::End();
}

}  // namespace ptcr::ui
