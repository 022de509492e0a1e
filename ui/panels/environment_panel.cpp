// The environment: background (constant / map / sky), sun and fog.
#include <imgui.h>

#include <cmath>
#include <string>

#include "ui/panels/edit_widgets.h"
#include "ui/panels/scene_panels.h"

namespace ptcr::ui {

namespace {

constexpr ChangeKind kEnv = ChangeKind::Lighting;

void background_editor(Document& doc, BackgroundDesc& b, const SceneDesc& s) {
    static const char* const kinds[] = {"constant colour", "environment map", "sky"};
    edit_enum(doc, "Kind", b.kind, kEnv, kinds, 3);
    switch (b.kind) {
        case BackgroundDesc::Kind::Constant:
            edit_color(doc, "Radiance", b.color, kEnv, true, 1e6f);
            break;
        case BackgroundDesc::Kind::Map: {
            const bool loaded = b.image >= 0 && b.image < static_cast<int>(s.images.size());
            ImGui::TextWrapped("Map: %s", b.path.empty() ? "(none)" : b.path.c_str());
            if (loaded) {
                const Image& img = s.images[static_cast<size_t>(b.image)];
                ImGui::TextDisabled("%d x %d, %s", img.width, img.height, img.is_float() ? "HDR" : "8-bit");
            } else {
                warning_text("No environment image is loaded: the background renders black. Load one with File > Environment map.");
            }
            edit_color(doc, "Tint", b.color, kEnv, true, 1e3f);
            edit_float(doc, "Intensity", b.intensity, kEnv, 0.0f, 1e6f, 0.01f, "%.4g");
            edit_float(doc, "Rotation", b.rotation_deg, kEnv, -360.0f, 360.0f, 0.5f, "%.1f deg");
            break;
        }
        case BackgroundDesc::Kind::Sky:
            edit_float(doc, "Turbidity", b.turbidity, kEnv, 1.0f, 20.0f, 0.02f, "%.2f");
            help_tooltip("1 = very clear, 3 = clear, 10 = hazy (up to 20)");
            edit_color(doc, "Ground albedo", b.ground_albedo, kEnv, false);
            edit_color(doc, "Tint", b.color, kEnv, true, 1e3f);
            edit_float(doc, "Intensity", b.intensity, kEnv, 0.0f, 1e6f, 0.01f, "%.4g");
            edit_float(doc, "Rotation", b.rotation_deg, kEnv, -360.0f, 360.0f, 0.5f, "%.1f deg");
            if (!s.sun.enabled) note_text("the sky is lit by the sun direction below even when the sun is off");
            break;
    }
}

void sun_editor(Document& doc, SunDesc& sun, const BackgroundDesc& b) {
    edit_bool(doc, "Enabled", sun.enabled, kEnv);
    edit_float(doc, "Elevation", sun.elevation_deg, kEnv, -90.0f, 90.0f, 0.25f, "%.1f deg");
    edit_float(doc, "Azimuth", sun.azimuth_deg, kEnv, -360.0f, 360.0f, 0.5f, "%.1f deg");
    help_tooltip("measured from +Z towards +X");
    edit_float(doc, "Angular diameter", sun.angular_diameter_deg, kEnv, 0.0f, 180.0f, 0.01f, "%.2f deg");
    help_tooltip("0 = a hard-shadow delta light; the real sun is 0.53");
    edit_color(doc, "Colour", sun.color, kEnv, true, 1e3f);
    edit_float(doc, "Irradiance", sun.irradiance, kEnv, 0.0f, 1e6f, 0.01f, "%.4g");
    help_tooltip("W/m^2 on a surface facing the sun, per unit of colour");
    edit_bool(doc, "Colour from sky model", sun.from_sky, kEnv);
    if (sun.from_sky && b.kind != BackgroundDesc::Kind::Sky)
        note_text("only with a sky background; otherwise colour and irradiance are used as is");
    else if (sun.from_sky)
        note_text("colour and irradiance act as tint and scale of the sky's sun");
}

void fog_editor(Document& doc, FogDesc& fog) {
    edit_bool(doc, "Enabled", fog.enabled, kEnv);
    MediumDesc& m = fog.medium;
    edit_vec3(doc, "Absorption (sigma_a)", m.sigma_a, kEnv, 0.0f, 1e3f, 0.001f, "%.4g");
    edit_vec3(doc, "Scattering (sigma_s)", m.sigma_s, kEnv, 0.0f, 1e3f, 0.001f, "%.4g");
    help_tooltip("per scene unit of length");
    edit_float(doc, "Phase g", m.g, kEnv, -0.99f, 0.99f);
    help_tooltip("Henyey-Greenstein asymmetry: < 0 back-scattering, > 0 forward");
    const Vec3 t = m.sigma_a + m.sigma_s;
    const float mean = (t.x + t.y + t.z) / 3.0f;
    if (mean > 0.0f) ImGui::TextDisabled("mean free path %.4g scene units", static_cast<double>(1.0f / mean));
    if (fog.enabled && !m.active()) warning_text("Fog is enabled but both coefficients are zero: it has no effect.");
}

}  // namespace

void draw_environment_panel(Document& doc, bool* open) {
    close_idle_edit(doc);
    if (!ImGui::Begin("Environment", open)) {
        ImGui::End();
        return;
    }
    SceneDesc& s = doc.scene_for_edit();
    if (ImGui::CollapsingHeader("Background", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::PushID("background");
        background_editor(doc, s.background, s);
        ImGui::PopID();
    }
    if (ImGui::CollapsingHeader("Sun", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::PushID("sun");
        sun_editor(doc, s.sun, s.background);
        ImGui::PopID();
    }
    if (ImGui::CollapsingHeader("Fog", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::PushID("fog");
        fog_editor(doc, s.fog);
        ImGui::PopID();
    }
    ImGui::End();
}

}  // namespace ptcr::ui
