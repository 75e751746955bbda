// `pivol diff`: error metrics of one image against another, for scripts and CI: a tolerance on
// the RMSE that fails the command, the per-pixel difference as an EXR, and warnings when the
// two images cannot be compared as they stand (other scenes, 8-bit previews).
#pragma once
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace pivol {

struct DiffCommandOptions {
    std::string image, reference;
    double epsilon = 0.01;
    bool json = false;
    std::optional<double> tolerance;  // on the RMSE
    std::string out;                  // difference image (EXR), none if empty
};

void add_diff_command(CLI::App& app, DiffCommandOptions& options);
// 0 ok, 1 the RMSE exceeds --tolerance (or writing --out failed), 2 bad input.
int run_diff_command(const DiffCommandOptions& options);

}  // namespace pivol
