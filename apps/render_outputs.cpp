// Output paths of `pivol render`.
#include "apps/render_outputs.h"

#include <filesystem>

#include "apps/denoised_image.h"
#include "apps/render_resume.h"
#include "core/base/error.h"
#include "core/base/number_text.h"
#include "core/base/path_identity.h"
#include "core/image/image_io.h"

namespace pivol {

namespace fs = std::filesystem;

namespace {

std::string with_extension(const std::string& path, const char* extension) {
    return fs::path(path).replace_extension(extension).string();
}

// out/cloud.exr at 2 s -> out/cloud_2s.exr
std::string snapshot_path(const std::string& output, double seconds) {
    const fs::path p(output);
    return (p.parent_path() / (p.stem().string() + "_" + number_text(seconds) + "s" + p.extension().string())).string();
}

void prepare(const Scene& scene, const std::string& path, const char* pointer) {
    try {
        prepare_output_file(path);
    } catch (const std::exception& e) {
        throw InputError(scene.file, pointer, e.what());
    }
}

}  // namespace

RenderOutputs resolve_render_outputs(const Scene& scene, const OutputRequest& request,
                                     const std::vector<double>& snapshot_seconds) {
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
    if (!outputs.png.empty() && image_extension(outputs.png) != ".png")
        throw InputError(scene.file, "/film/png", "\"" + outputs.png + "\" must end in .png (the preview is a PNG)");
    for (double t : snapshot_seconds) outputs.snapshots.push_back(snapshot_path(outputs.exr, t));
    outputs.partial = partial_path(outputs.exr);
    if (scene.film.denoise) {
        outputs.denoised_exr = denoised_path(outputs.exr);
        if (!outputs.png.empty()) outputs.denoised_png = denoised_path(outputs.png);
    }
    return outputs;
}

void prepare_render_outputs(const Scene& scene, const RenderOutputs& outputs, const std::string& resume) {
    std::vector<RoleOfFile> read = {{scene.file, "the scene file"}};
    for (const std::string& input : scene.input_files) read.push_back({input, "a file the scene reads"});
    std::vector<RoleOfFile> written;
    // The EXR and the partial image may replace the image resumed: each holds all its samples.
    auto check = [&](const std::string& path, const std::string& role, const char* pointer, bool holds_resumed) {
        if (path.empty()) return;
        std::vector<RoleOfFile> taken = read;
        taken.insert(taken.end(), written.begin(), written.end());
        if (!holds_resumed) taken.push_back({resume, "the image to resume"});
        if (const auto problem = replaced_file_problem(path, taken))
            throw InputError(scene.file, pointer, role + " " + *problem);
        written.push_back({path, role});
    };
    check(outputs.exr, "the EXR", "/film/output", true);
    check(outputs.png, "the PNG preview", "/film/png", false);
    for (const std::string& snapshot : outputs.snapshots) check(snapshot, "the snapshot", "/film/output", false);
    check(outputs.partial, "the partial image kept on interruption", "/film/output", true);
    check(outputs.denoised_exr, "the denoised EXR", "/film/output", false);
    check(outputs.denoised_png, "the denoised PNG", "/film/png", false);
    prepare(scene, outputs.exr, "/film/output");
    if (!outputs.png.empty()) prepare(scene, outputs.png, "/film/png");
}

}  // namespace pivol
