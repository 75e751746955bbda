// `pivol diff IMAGE REFERENCE`: prints MSE, RMSE, relMSE, MAE, per-channel bias and the
// object's speckle and block agreement (object_metrics.h); with
// --tolerance, exits 1 when the RMSE exceeds it; with --out, writes image - reference.
#include "apps/diff_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "apps/command_errors.h"
#include "apps/command_line.h"
#include "apps/metrics.h"
#include "apps/object_metrics.h"
#include "core/base/error.h"
#include "core/base/input_file.h"
#include "core/base/path_identity.h"
#include "core/image/image_io.h"

namespace pivol {

void add_diff_command(CLI::App& app, DiffCommandOptions& o) {
    CLI::App* cmd = app.add_subcommand("diff", "Error metrics of an image against a reference EXR");
    cmd->add_option("image", o.image, "Image to judge")->required();
    cmd->add_option("reference", o.reference, "Reference image")->required();
    cmd->add_option("--epsilon", o.epsilon, with_default("Epsilon of relMSE = mean (x-r)^2/(r+eps)^2", o.epsilon))
        ->check(finite_number())
        ->check(CLI::PositiveNumber);
    cmd->add_option("--tolerance", o.tolerance,
                    with_default("Largest RMSE accepted: above it pivol diff exits with 1", "none"))
        ->check(finite_number())
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--out", o.out,
                    with_default("Write the per-pixel difference image - reference here (EXR)", "none"));
    cmd->add_flag("--json", o.json, "Print one JSON object instead of a table");
}

namespace {

ImageRGB read_input(const std::string& path) {
    if (const auto problem = input_file_problem(path)) throw InputError(path, "", "the image " + *problem);
    try {
        return read_exr(path);
    } catch (const std::exception& e) {
        throw InputError("", "", e.what());
    }
}

void check_difference_path(const DiffCommandOptions& o) {
    const std::string& path = o.out;
    if (image_extension(path) != ".exr")
        throw InputError("--out", "", "\"" + path + "\": the difference image is written as .exr (signed floats)");
    if (const auto problem =
            replaced_file_problem(path, {{o.image, "the image judged"}, {o.reference, "the reference"}}))
        throw InputError("--out", "", *problem);
    try {
        prepare_output_file(path);
    } catch (const std::exception& e) {
        throw InputError("--out", "", e.what());
    }
}

// Images of one scene by other integrators or seeds (what diff is for) share this hash.
std::string scene_hash(const ImageRGB& image) {
    const auto it = image.metadata.find("pivol:sceneOnlyHash");
    const std::string* hash = it == image.metadata.end() ? nullptr : std::get_if<std::string>(&it->second);
    return hash ? *hash : "";
}

// What makes the numbers mean less than they seem; printed on stderr, so --json stays parseable.
void warn_about_inputs(const DiffCommandOptions& o, const ImageRGB& a, const ImageRGB& b) {
    const std::string ha = scene_hash(a), hb = scene_hash(b);
    if (!ha.empty() && !hb.empty() && ha != hb)
        std::fprintf(stderr,
                     "pivol: warning: the images were rendered from different scenes or overrides "
                     "(pivol:sceneOnlyHash %s and %s): the difference is not only error\n",
                     ha.c_str(), hb.c_str());
    for (const auto& [path, image] : {std::pair{&o.image, &a}, std::pair{&o.reference, &b}})
        if (!image->stored_as_float)
            std::fprintf(stderr,
                         "pivol: warning: %s stores %s integers, not floats: a display image (clamped, likely "
                         "sRGB-encoded), so these are not errors in radiance\n",
                         path->c_str(), image->stored_type.c_str());
}

std::vector<float> difference(const std::vector<float>& image, const std::vector<float>& reference) {
    std::vector<float> d(image.size());
    for (size_t i = 0; i < d.size(); ++i) d[i] = image[i] - reference[i];
    return d;
}

// A number in JSON: null where it is not finite (an image holding NaN or Inf), which JSON cannot write.
std::string json_number(double value) {
    if (!std::isfinite(value)) return "null";
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

// NaN is within no tolerance.
bool within_tolerance(const ImageMetrics& m, double tolerance) { return m.rmse <= tolerance; }

void print_metrics(const DiffCommandOptions& o, const ImageMetrics& m, const ObjectMetrics& object) {
    if (o.json) {
        std::printf(
            "{\"mse\": %s, \"rmse\": %s, \"rel_mse\": %s, \"mae\": %s, \"epsilon\": %g, "
            "\"mean_bias\": [%s, %s, %s], \"object_pixels\": %zu, \"speckle_fraction\": %s, "
            "\"interior_pixels\": %zu, \"interior_speckle_fraction\": %s, "
            "\"object_blocks\": %zu, \"blocks_within_10_percent\": %s",
            json_number(m.mse).c_str(), json_number(m.rmse).c_str(), json_number(m.rel_mse).c_str(),
            json_number(m.mae).c_str(), m.epsilon, json_number(m.mean_bias.r).c_str(),
            json_number(m.mean_bias.g).c_str(), json_number(m.mean_bias.b).c_str(), object.object_pixels,
            json_number(object.speckle_fraction).c_str(), object.interior_pixels,
            json_number(object.interior_speckle_fraction).c_str(), object.blocks,
            json_number(object.blocks_within_10_percent).c_str());
        if (o.tolerance)
            std::printf(", \"tolerance\": %.9g, \"within_tolerance\": %s", *o.tolerance,
                        within_tolerance(m, *o.tolerance) ? "true" : "false");
        std::printf("}\n");
    } else {
        std::printf(
            "MSE      %.6g\nRMSE     %.6g\nrelMSE   %.6g  (epsilon %g)\nMAE      %.6g\n"
            "bias     %.6g %.6g %.6g  (mean image - reference, R G B)\n"
            "speckle  %.4g %%  of %zu object pixels (off their 3x3 median by more than 50 %%); %.4g %% of the "
            "%zu inside it\n"
            "blocks   %.4g %%  of %zu 8x8 object blocks within 10 %% of the reference\n",
            m.mse, m.rmse, m.rel_mse, m.epsilon, m.mae, m.mean_bias.r, m.mean_bias.g, m.mean_bias.b,
            100.0 * object.speckle_fraction, object.object_pixels, 100.0 * object.interior_speckle_fraction,
            object.interior_pixels, 100.0 * object.blocks_within_10_percent, object.blocks);
    }
}

int diff(const DiffCommandOptions& o) {
    if (!o.out.empty()) check_difference_path(o);
    const ImageRGB a = read_input(o.image), b = read_input(o.reference);
    if (a.width != b.width || a.height != b.height)
        throw InputError("", "",
                         o.image + " is " + std::to_string(a.width) + "x" + std::to_string(a.height) + " but " +
                             o.reference + " is " + std::to_string(b.width) + "x" + std::to_string(b.height));
    warn_about_inputs(o, a, b);
    const ImageMetrics m = compare_images(a.rgb, b.rgb, o.epsilon);
    if (!o.out.empty()) {
        const std::vector<float> d = difference(a.rgb, b.rgb);
        write_exr(o.out, a.width, a.height, {{"", &d}},
                  {{"pivol:difference", o.image + " - " + o.reference}, {"pivol:rmse", float(m.rmse)}});
    }
    print_metrics(o, m, object_metrics(a.rgb, b.rgb, a.width, a.height));
    if (o.tolerance && !within_tolerance(m, *o.tolerance)) {
        std::fprintf(stderr, "pivol: RMSE %.6g is not within the tolerance %.6g\n", m.rmse, *o.tolerance);
        return 1;
    }
    return 0;
}

}  // namespace

int run_diff_command(const DiffCommandOptions& o) {
    return run_reporting_errors("diff", [&] { return diff(o); });
}

}  // namespace pivol
