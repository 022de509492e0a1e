#pragma once
// The interactive viewer's entry point (ptcr view). Only ui/ includes GL, GLFW or ImGui; this
// header does not.
#include <string>

namespace ptcr::ui {

struct ViewerOptions {
    std::string scene = "builtin:cornell";
    int width = 1280, height = 800;   ///< initial window size
    double exit_after = 0.0;          ///< > 0: quit after this many seconds
    std::string screenshot;           ///< PNG of the window written when the viewer exits
    int threads = 0;
    bool quiet = false;
};

/// Opens the window and runs until it is closed. Returns a process exit code.
int run_viewer(const ViewerOptions& options);

}  // namespace ptcr::ui
