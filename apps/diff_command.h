// `pivol diff`: error metrics of one EXR against another, for scripts and CI.
#pragma once
#include <CLI/CLI.hpp>

#include <string>

namespace pivol {

struct DiffCommandOptions {
    std::string image, reference;
    double epsilon = 0.01;
    bool json = false;
};

void add_diff_command(CLI::App& app, DiffCommandOptions& options);
int run_diff_command(const DiffCommandOptions& options);  // 0 ok, 2 bad input

}  // namespace pivol
