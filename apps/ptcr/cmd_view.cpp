// `ptcr view [SCENE]` (and `ptcr` alone): the interactive viewer.
#include <cmath>
#include <cstdio>

#include "cli_common.h"
#include "commands.h"
#ifdef PTCR_HAVE_VIEWER
#include "ui/viewer.h"
#endif

namespace ptcr::cli {

void add_view_command(CLI::App& app, ViewOptions& o) {
    CLI::App* cmd = app.add_subcommand("view", "Open the interactive viewer (the default without a command)");
    cmd->add_option("scene", o.scene, "Scene file or builtin:NAME (default builtin:cornell)");
    cmd->add_option("--exit-after", o.exit_after, "Quit after this many seconds (for scripts and tests)");
    cmd->add_option("--screenshot", o.screenshot, "Save the window (panels included) as PNG when the viewer exits");
    cmd->add_option("--width", o.width, "Window width (default 1280)");
    cmd->add_option("--height", o.height, "Window height (default 800)");
    cmd->add_option("--threads", o.threads, "Render threads (default: all cores)");
    cmd->add_flag("-q,--quiet", o.quiet, "No summary on exit");
    // Scripting the window as a user would (tests): drops and a selection after the first load.
    cmd->add_option("--drop", o.drop, "After the scene loads, handle these files as if dropped on the window")
        ->group("Scripting");
    cmd->add_option("--drop-answer", o.drop_answer, "Dropped scenes: add or replace (default: ask in a dialog)")
        ->group("Scripting");
    cmd->add_option("--select", o.select, "After loading (and the drops), select the object of this name")
        ->group("Scripting");
}

int run_view(const ViewOptions& o) {
    auto usage = [](const std::string& m) {
        std::fprintf(stderr, "error: %s\nRun with --help for more information.\n", m.c_str());
        return kExitUsage;
    };
    if (!std::isfinite(o.exit_after) || o.exit_after < 0.0 || o.exit_after > 1e7)
        return usage("--exit-after must be a positive number of seconds");
    if (o.width < 64 || o.width > 16384 || o.height < 64 || o.height > 16384)
        return usage("--width and --height must be between 64 and 16384");
    if (o.threads < 0 || o.threads > 4096) return usage("--threads must be between 0 (all) and 4096");
    if (!o.drop_answer.empty() && o.drop_answer != "add" && o.drop_answer != "replace")
        return usage("--drop-answer must be add or replace");
    if (!o.screenshot.empty() && o.exit_after <= 0.0)
        return usage("--screenshot needs --exit-after (the screenshot is taken when the viewer exits)");
#ifdef PTCR_HAVE_VIEWER
    ui::ViewerOptions v;
    v.scene = o.scene.empty() ? std::string("builtin:cornell") : o.scene;
    v.width = o.width;
    v.height = o.height;
    v.exit_after = o.exit_after;
    v.screenshot = o.screenshot;
    v.threads = o.threads;
    v.quiet = o.quiet;
    v.drop = o.drop;
    v.drop_answer = o.drop_answer;
    v.select = o.select;
    return ui::run_viewer(v);
#else
    std::fprintf(stderr,
                 "error: this ptcr was built without the viewer (GLFW, libepoxy or Dear ImGui were not "
                 "found at configure time: install libglfw3-dev libepoxy-dev libimgui-dev and "
                 "re-run cmake). Use `ptcr render` for headless rendering.\n");
    return kExitFailure;
#endif
}

}  // namespace ptcr::cli
