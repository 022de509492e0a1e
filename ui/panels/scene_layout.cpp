// The scene panels in the viewer's layout (ui/panels/view_panels.h).
#include <imgui.h>

#include <algorithm>

#include "ui/panels/scene_panels.h"
#include "ui/panels/view_panels.h"

namespace ptcr::ui {

ScenePanelActions scene_panels(Document& doc, Panels& panels, const CameraDesc& view, double view_aspect) {
    // The scene panels edit the document through edit steps; the viewer picks the changes up
    // from Document::version(). Their windows get a place in the layout here, on first use:
    // left column, then beside it.
    ScenePanelActions out;
    const ImGuiIO& io = ImGui::GetIO();
    auto place = [&](float x, float y, float w, float h) {
        ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(w, std::min(h, io.DisplaySize.y - y - 10)), ImGuiCond_FirstUseEver);
    };
    if (panels.outline) {
        place(10, 26, 300, 250);
        // New primitives go in front of the view the user is looking through, not the file's camera.
        OutlineActions actions;
        actions.view = &view;
        actions.view_aspect = view_aspect;
        draw_outline_panel(doc, &panels.outline, &actions);
        out.view_camera = actions.view_camera;
        out.frame_selection = actions.frame_selection;
    }
    if (panels.inspector) {
        place(10, 284, 300, 340);
        draw_inspector_panel(doc, &panels.inspector);
    }
    if (panels.material) {
        place(320, 26, 340, 560);
        draw_material_panel(doc, &panels.material);
    }
    if (panels.lights) {
        place(670, 26, 300, 400);
        draw_lights_panel(doc, &panels.lights);
    }
    if (panels.environment) {
        place(670, 26, 300, 420);
        draw_environment_panel(doc, &panels.environment);
    }
    return out;
}

}  // namespace ptcr::ui
