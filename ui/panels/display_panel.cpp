// The Display panel (ui/panels/view_panels.h): tone mapping and the denoiser, both applied to
// the accumulated image; neither restarts rendering.
#include <imgui.h>

#include "ui/panels/view_panels.h"

namespace ptcr::ui {

namespace {
const char* kToneMaps[] = {"None (clamp)", "Reinhard", "ACES fitted", "Khronos PBR Neutral", "AgX"};
const char* kDenoisers[] = {"Off", "A-trous (albedo, normal, depth)", "3x3 median"};

// The denoise section. `shown_view`: debug views are shown raw.
void denoise_section(ViewDenoiseSettings& d, DebugView shown_view) {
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
    if (d.mode != DenoiseMode::Off && shown_view != DebugView::Beauty) ImGui::TextDisabled("Debug views are shown raw.");
}
}  // namespace

bool display_panel(ViewState& view, ViewDenoiseSettings& denoise) {
    const ViewDenoiseSettings before = denoise;
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 330, 340), ImGuiCond_FirstUseEver);  // below the Render panel
    ImGui::SetNextWindowSize(ImVec2(320, 160), ImGuiCond_FirstUseEver);  // above Statistics at 800 px; scrolls
    if (!ImGui::Begin("Display", &view.panels.display)) {
        ImGui::End();
        return false;
    }
    DisplaySettings& disp = view.disp;
    ImGui::PushItemWidth(150);
    ImGui::SliderFloat("Exposure (EV)", &disp.exposure_ev, -10.0f, 10.0f, "%+.2f");
    int tm = static_cast<int>(disp.tonemap);
    if (ImGui::Combo("Tone mapping", &tm, kToneMaps, IM_ARRAYSIZE(kToneMaps))) disp.tonemap = static_cast<ToneMap>(tm);
    ImGui::Checkbox("Dither", &disp.dither);
    ImGui::TextDisabled("Display changes never restart rendering.");
    denoise_section(denoise, view.rs.integrator.debug_view);
    ImGui::PopItemWidth();
    ImGui::End();
    return !(denoise == before);
}

}  // namespace ptcr::ui
