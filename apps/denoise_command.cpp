// `pivol denoise`.
#include "apps/denoise_command.h"

#include <cstdio>
#include <filesystem>

#include "apps/command_errors.h"
#include "apps/command_line.h"
#include "apps/denoised_image.h"
#include "core/base/error.h"
#include "core/base/input_file.h"
#include "core/base/path_identity.h"

namespace pivol {

namespace fs = std::filesystem;

void add_denoise_command(CLI::App& app, DenoiseCommandOptions& o) {
    CLI::App* cmd = app.add_subcommand(
        "denoise", "Denoise an EXR rendered with feature buffers (--aovs) by NFOR, writing IMAGE.denoised.exr");
    cmd->add_option("image", o.image, "EXR rendered with --aovs")->required();
    cmd->add_option("-o,--output", o.output, with_default("Denoised EXR", "IMAGE.denoised.exr"));
    cmd->add_option("--png", o.png, with_default("PNG preview of the denoised image", "the output's name, .png"));
    cmd->add_flag("--no-png", o.no_png, "Write no PNG preview");
    cmd->add_option("--exposure", o.exposure,
                    with_default("Exposure of the PNG preview in stops, or 'auto': the 99th percentile at white", "0"))
        ->check(finite_number("auto"));
}

namespace {

DenoisedOutputs resolve_outputs(const DenoiseCommandOptions& o) {
    DenoisedOutputs out;
    out.exr = o.output.empty() ? denoised_path(o.image) : o.output;
    if (image_extension(out.exr) != ".exr")
        throw InputError("--output", "", "\"" + out.exr + "\" must end in .exr (the denoised image is linear floats)");
    if (!o.no_png) out.png = o.png.empty() ? fs::path(out.exr).replace_extension(".png").string() : o.png;
    if (!out.png.empty() && image_extension(out.png) != ".png")
        throw InputError("--png", "", "\"" + out.png + "\" must end in .png");
    const std::vector<RoleOfFile> read = {{o.image, "the image denoised"}};
    for (const auto& [path, option] : {std::pair{out.exr, "--output"}, std::pair{out.png, "--png"}}) {
        if (path.empty()) continue;
        if (const auto problem = replaced_file_problem(path, read)) throw InputError(option, "", *problem);
        try {
            prepare_output_file(path);
        } catch (const std::exception& e) {
            throw InputError(option, "", e.what());
        }
    }
    return out;
}

int denoise(const DenoiseCommandOptions& o) {
    if (const auto problem = input_file_problem(o.image)) throw InputError(o.image, "", "the image " + *problem);
    ImageRGB image;
    try {
        image = read_exr(o.image);
    } catch (const std::exception& e) {
        throw InputError("", "", e.what());
    }
    DenoiserInput input;
    try {
        input = read_denoiser_input(o.image, image);
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError("", "", e.what());
    }
    DenoisedOutputs out = resolve_outputs(o);
    out.exposure = o.exposure == "auto" ? auto_exposure(image.rgb) : std::stod(o.exposure);
    ImageMetadata metadata = image.metadata;
    metadata["pivol:denoisedFrom"] = o.image;
    const double seconds = write_denoised(input, out, metadata).seconds;
    std::printf("wrote %s%s%s (%.3f s)\n", out.exr.c_str(), out.png.empty() ? "" : " and ", out.png.c_str(), seconds);
    return 0;
}

}  // namespace

int run_denoise_command(const DenoiseCommandOptions& o) {
    return run_reporting_errors("denoise", [&] { return denoise(o); });
}

}  // namespace pivol
