// ptcr: the command-line entry point (view, render, info, bench, scenes). No command opens the viewer.
#include <cstdio>

#include "commands.h"
#include "cli_common.h"
#include "engine/builtin_scenes.h"

int main(int argc, char** argv) {
    using namespace ptcr::cli;
    CLI::App app{"PTCR: a physically based CPU path tracer"};
    app.set_version_flag("--version", std::string("ptcr ") + PTCR_VERSION);
    app.require_subcommand(0, 1);

    RenderOptions render_opt;
    add_render_command(app, render_opt);
    InfoOptions info_opt;
    add_info_command(app, info_opt);
    BenchOptions bench_opt;
    add_bench_command(app, bench_opt);
    ConvergeOptions converge_opt;
    add_converge_command(app, converge_opt);
    CLI::App* scenes = app.add_subcommand("scenes", "List the built-in scenes, one per line");
    ViewOptions view_opt;
    add_view_command(app, view_opt);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);  // prints help, version or the error
        return code == 0 ? kExitOk : kExitUsage;
    }
    try {
        if (app.got_subcommand("render")) return run_render(render_opt);
        if (app.got_subcommand("info")) return run_info(info_opt);
        if (app.got_subcommand("bench")) return run_bench(bench_opt);
        if (app.got_subcommand("converge")) return run_converge(converge_opt);
        if (scenes->parsed()) return run_scenes();
        return run_view(view_opt);  // no command: the viewer on builtin:cornell
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kExitFailure;
    }
}
