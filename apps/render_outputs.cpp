// Output paths of `pivol render`.
#include "apps/render_outputs.h"

#include <filesystem>

#include "core/base/error.h"
#include "core/image/image_io.h"

namespace pivol {

namespace fs = std::filesystem;

namespace {

std::string with_extension(const std::string& path, const char* extension) {
    return fs::path(path).replace_extension(extension).string();
}

void prepare(const Scene& scene, const std::string& path, const char* pointer) {
    try {
        prepare_output_file(path);
    } catch (const std::exception& e) {
        throw InputError(scene.file, pointer, e.what());
    }
}

}  // namespace

RenderOutputs resolve_render_outputs(const Scene& scene, const OutputRequest& request) {
    const bool from_command_line = !request.output.empty();
    const std::string output = from_command_line ? request.output : scene.film.output;
    const std::string extension = image_extension(output);
    RenderOutputs outputs;
    std::string implied_png;
    if (extension == ".exr") {
        outputs.exr = output;
        if (!from_command_line)
            implied_png = scene.film.png;
        else if (!scene.film.png.empty())
            implied_png = with_extension(output, ".png");
    } else if (extension == ".png") {
        outputs.exr = with_extension(output, ".exr");
        implied_png = output;
    } else if (fs::is_directory(output)) {
        throw InputError(scene.file, "/film/output", "\"" + output + "\" is a folder; name the EXR to write in it");
    } else {
        throw InputError(scene.file, "/film/output",
                         "\"" + output + "\" ends in " +
                             (extension.empty() ? "no extension" : "\"" + extension + "\"") +
                             "; pivol writes .exr (or .png: the PNG preview, with the EXR beside it)");
    }
    if (!request.no_png) outputs.png = request.png.empty() ? implied_png : request.png;
    return outputs;
}

void prepare_render_outputs(const Scene& scene, const RenderOutputs& outputs) {
    prepare(scene, outputs.exr, "/film/output");
    if (!outputs.png.empty()) prepare(scene, outputs.png, "/film/png");
}

}  // namespace pivol
