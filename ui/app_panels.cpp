// The panels of a frame: which are drawn, with what state, and what App does for them
// (the panels themselves: ui/panels/view_panels.h and scene_panels.h).
#include <imgui.h>

#include "engine/editor/manipulate.h"
#include "ui/app.h"
#include "ui/panels/view_panels.h"

namespace ptcr::ui {

void App::draw_panels() {
    Panels& p = view_.panels;
    if (p.render) render_panel(view_);  // the settings reach the controller in sync_render
    if (p.stats) {
        StatsInputs in;
        in.render = ctrl_.stats();
        in.noise = ctrl_.noise_history();
        if (auto scene = ctrl_.baked_scene())
            in.baked = BakedSceneCounts{scene->triangle_count(), scene->sphere_count(), scene->lights().size()};
        in.shown_preview = sync_.shown_preview;
        in.target_noise = view_.rs.target_noise;
        stats_panel(in, clock_.times, &p.stats);
    }
    if (p.camera) {
        const CameraPanelActions a = camera_panel(cam_, view_);
        if (a.scene_camera && !doc_->scene().cameras.empty()) cam_.reset(doc_->scene().cameras.front());
        if (a.frame_all) frame_all();
    }
    if (p.display) {
        ViewDenoiseSettings denoise = ctrl_.denoise_settings();
        if (display_panel(view_, denoise)) ctrl_.set_denoise(denoise);  // never restarts rendering
    }
    const ScenePanelActions a = scene_panels(*doc_, p, cam_.camera(), size_.aspect(0.0));
    if (a.view_camera >= 0 && a.view_camera < static_cast<int>(doc_->scene().cameras.size()))
        cam_.reset(doc_->scene().cameras[static_cast<size_t>(a.view_camera)]);
    if (a.frame_selection) frame_selection();
    if (p.help) help_panel(&p.help);
    messages_panel(messages_, loads_.job ? &loads_.job->path : nullptr, MessageLog::Clock::now());
}

}  // namespace ptcr::ui
