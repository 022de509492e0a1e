#include "ui/view_state.h"

namespace ptcr::ui {

const char* render_change_name(RenderChange c) {
    switch (c) {
        case RenderChange::None: return "none";
        case RenderChange::Continues: return "continues";
        case RenderChange::Restarts: return "restarts";
    }
    return "?";
}

RenderChange render_change(const ViewState& before, const ViewState& after) {
    const ViewRenderSettings &a = before.rs, &b = after.rs;
    if (!same_content(a, b) || before.resolution_scale != after.resolution_scale)
        return RenderChange::Restarts;
    if (a != b || before.paused != after.paused) return RenderChange::Continues;
    return RenderChange::None;
}

}  // namespace ptcr::ui
