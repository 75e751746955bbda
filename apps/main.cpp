// pivol: the command-line entry point; one subcommand per file.
#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/command_line.h"
#include "apps/compare_command.h"
#include "apps/denoise_command.h"
#include "apps/diff_command.h"
#include "apps/merge_command.h"
#include "apps/render_command.h"
#include "apps/render_job.h"

int main(int argc, char** argv) {
    CLI::App app{"pivol " PIVOL_VERSION ": path-integral and Monte Carlo light transport in participating media"};
    app.set_version_flag("--version", std::string("pivol ") + PIVOL_VERSION);
    app.require_subcommand(1);
    pivol::RenderCommandOptions render;
    pivol::add_render_command(app, render);
    pivol::CompareCommandOptions compare;
    pivol::add_compare_command(app, compare);
    pivol::DiffCommandOptions diff;
    pivol::add_diff_command(app, diff);
    pivol::MergeCommandOptions merge;
    pivol::add_merge_command(app, merge);
    pivol::DenoiseCommandOptions denoise;
    pivol::add_denoise_command(app, denoise);
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);  // --help, --version
    } catch (const CLI::ParseError& e) {
        return pivol::report_parse_error(app, e);
    }
    if (app.got_subcommand("render")) return pivol::run_render_command(render);
    if (app.got_subcommand("compare")) return pivol::run_compare_command(compare);
    // Every rank would do the whole work and write the same files.
    if (pivol::launched_ranks() > 1) {
        std::cerr << "pivol: error: only `pivol render` and `pivol compare` run as several MPI ranks; run `pivol "
                  << app.get_subcommands().front()->get_name() << "` as one process\n";
        return 2;
    }
    if (app.got_subcommand("diff")) return pivol::run_diff_command(diff);
    if (app.got_subcommand("merge")) return pivol::run_merge_command(merge);
    if (app.got_subcommand("denoise")) return pivol::run_denoise_command(denoise);
    return 2;
}
