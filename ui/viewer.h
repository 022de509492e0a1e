#pragma once
// The interactive viewer's entry point (ptcr view). Only ui/ includes GL, GLFW or ImGui; this
// header does not.
#include <string>
#include <vector>

namespace ptcr::ui {

struct ViewerOptions {
    std::string scene = "builtin:cornell";
    int width = 1280, height = 800;   ///< initial window size
    double exit_after = 0.0;          ///< > 0: quit after this many seconds
    std::string screenshot;           ///< PNG of the window written when the viewer exits
    int threads = 0;
    bool quiet = false;
    // For scripts and tests (hidden options of `ptcr view`): once the first scene is loaded,
    // these files go through the drop handler as if dropped on the window, and a dropped scene
    // is added or replaces the scene as `drop_answer` says ("add", "replace"; empty: ask).
    std::vector<std::string> drop;
    std::string drop_answer;
    std::string select;  ///< once loaded (and after the drops), select the object of this name
};

/// Opens the window and runs until it is closed. Returns a process exit code.
int run_viewer(const ViewerOptions& options);

}  // namespace ptcr::ui
