// `pivol denoise IMAGE.exr`: the denoised image of an EXR rendered with feature buffers
// (--aovs), written beside it as IMAGE.denoised.exr and its PNG preview (denoised_image.h).
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace pivol {

struct DenoiseCommandOptions {
    std::string image;
    std::string output;  // empty: IMAGE.denoised.exr
    std::string png;     // empty: the output's stem .png
    bool no_png = false;
    std::string exposure = "0";  // of the preview: stops or "auto"
};

void add_denoise_command(CLI::App& app, DenoiseCommandOptions& options);
// 0 ok, 2 bad input (no feature buffers, an output that would replace the input), 1 a failure.
int run_denoise_command(const DenoiseCommandOptions& options);

}  // namespace pivol
