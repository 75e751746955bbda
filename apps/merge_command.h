// `pivol merge PART.exr... -o OUT.exr`: the parts that `render --samples A:B` wrote for one image
// (same scene, seed, integrator and parameters; disjoint sample ranges) combined into the image
// one run over all their samples gives, bit for bit (the film's sums are exact: film.h). How a
// render farm or a Slurm job array (tools/slurm_render.sh) splits one image into jobs.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace pivol {

struct MergeCommandOptions {
    std::vector<std::string> parts;
    std::string output;
    std::string png;  // optional sRGB preview
};

void add_merge_command(CLI::App& app, MergeCommandOptions& options);
// 0 ok, 2 a part is unreadable, incomplete or does not belong with the others (the message
// names it), 1 writing failed.
int run_merge_command(const MergeCommandOptions& options);

}  // namespace pivol
