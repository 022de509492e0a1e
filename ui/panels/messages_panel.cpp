// The Messages panel (ui/panels/view_panels.h).
#include <imgui.h>

#include "ui/panels/view_panels.h"

namespace ptcr::ui {

bool messages_panel(MessageLog& log, const std::string* loading, MessageLog::Clock::time_point now) {
    if (!log.visible(loading != nullptr, now)) return false;
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(330, io.DisplaySize.y - 130), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(600, 110), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Messages")) {
        ImGui::End();
        return true;
    }
    if (loading) ImGui::TextColored(ImVec4(0.5f, 0.8f, 1, 1), "loading %s ...", loading->c_str());
    for (const MessageLog::Entry& m : log.entries) {
        if (m.error) ImGui::TextColored(ImVec4(1, 0.45f, 0.45f, 1), "%s", m.text.c_str());
        else ImGui::TextUnformatted(m.text.c_str());
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
    if (ImGui::Button("Dismiss")) log.dismiss();
    ImGui::End();
    return true;
}

}  // namespace ptcr::ui
