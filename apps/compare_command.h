// `pivol compare`: several integrators on one scene, each rendered progressively against one
// reference, error measured at a list of time budgets; writes a report a person reads.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace pivol {

struct CompareCommandOptions {
    std::string scene;
    std::vector<std::string> integrators;  // empty: compared_by_default(scene)
    std::string reference = "auto";
    double reference_budget = 0.0;  // seconds; 0: 16 times the largest budget
    std::vector<double> budgets{1, 2, 4, 8, 16, 32};
    std::string out;  // default out/compare/<scene name>
    int width = 0, height = 0, threads = 0;
    double epsilon = 0.01;
    std::string exposure = "auto";  // of the strip's previews: stops, or auto from the reference
    std::vector<std::string> defines;
    bool quiet = false;
    bool lenient = false;  // a pbrt-v4 scene: skip what pivol does not render, with warnings
};

void add_compare_command(CLI::App& app, CompareCommandOptions& options);
// 0 ok, 2 bad input, 1 failure while rendering or writing the report.
int run_compare_command(const CompareCommandOptions& options);

}  // namespace pivol
