// `pivol diff IMAGE.exr REFERENCE.exr`: prints MSE, RMSE, relMSE, MAE and per-channel bias.
#include "apps/diff_command.h"

#include <cstdio>
#include <iostream>

#include "apps/command_line.h"
#include "core/image_io.h"
#include "core/metrics.h"

namespace pivol {

void add_diff_command(CLI::App& app, DiffCommandOptions& o) {
    CLI::App* cmd = app.add_subcommand("diff", "Error metrics of an EXR against a reference EXR");
    cmd->add_option("image", o.image, "Image to judge")->required();
    cmd->add_option("reference", o.reference, "Reference image")->required();
    cmd->add_option("--epsilon", o.epsilon, with_default("Epsilon of relMSE = mean (x-r)^2/(r+eps)^2", o.epsilon))
        ->check(finite_number())
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--json", o.json, "Print one JSON object instead of a table");
}

int run_diff_command(const DiffCommandOptions& o) {
    try {
        const ImageRGB a = read_exr(o.image), b = read_exr(o.reference);
        if (a.width != b.width || a.height != b.height) {
            std::cerr << "pivol: error: " << o.image << " is " << a.width << "x" << a.height << " but " << o.reference
                      << " is " << b.width << "x" << b.height << "\n";
            return 2;
        }
        const ImageMetrics m = compare_images(a.rgb, b.rgb, o.epsilon);
        if (o.json) {
            std::printf("{\"mse\": %.9g, \"rmse\": %.9g, \"rel_mse\": %.9g, \"mae\": %.9g, \"epsilon\": %g, "
                        "\"mean_bias\": [%.9g, %.9g, %.9g]}\n",
                        m.mse, m.rmse, m.rel_mse, m.mae, m.epsilon, m.mean_bias.r, m.mean_bias.g, m.mean_bias.b);
        } else {
            std::printf("MSE      %.6g\nRMSE     %.6g\nrelMSE   %.6g  (epsilon %g)\nMAE      %.6g\n"
                        "bias     %.6g %.6g %.6g  (mean image - reference, R G B)\n",
                        m.mse, m.rmse, m.rel_mse, m.epsilon, m.mae, m.mean_bias.r, m.mean_bias.g, m.mean_bias.b);
        }
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "pivol: error: " << e.what() << "\n";
        return 2;
    }
}

}  // namespace pivol
