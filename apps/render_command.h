// `pivol render`: one scene to one image.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace pivol {

struct RenderCommandOptions {
    std::string scene;
    std::string output, png, integrator;
    bool no_png = false;
    std::string exposure;  // of the preview: stops, "auto", or empty for the scene's
    int spp = 0, width = 0, height = 0, threads = 0, tile_size = 16;
    double time_budget = 0.0;
    double noise_threshold = -1.0;  // < 0: the scene's film.noise_threshold
    std::vector<double> snapshots;  // seconds
    long long seed = -1;
    std::vector<std::string> defines;
    std::string resume;    // a partial image to continue
    std::string samples;   // "A:B": render only sample indices [A, B) of every pixel
    bool aovs = false;     // the feature buffers in the EXR (film.aovs)
    bool denoise = false;  // also OUT.denoised.exr (film.denoise)
    bool quiet = false;
    bool lenient = false;         // a pbrt-v4 scene: skip what pivol does not render, with warnings
    bool keep_nonfinite = false;  // write an image whose pixels overflow the EXR's floats
};

void add_render_command(CLI::App& app, RenderCommandOptions& options);
// Returns the process exit code: 0 ok, 2 bad input, 1 runtime failure, 130 interrupted
// (SIGINT/SIGTERM; the samples so far are then written to OUT.partial.exr).
int run_render_command(const RenderCommandOptions& options);

}  // namespace pivol
