// `pivol compare SCENE.json`: the reference (given, or rendered once with volpath and cached
// by the scene's content hash), then each integrator rendered progressively for the largest
// budget, its image measured and saved as each budget passes.
#include "apps/compare_command.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string_view>

#include "apps/command_line.h"
#include "apps/compare_page.h"
#include "apps/compare_report.h"
#include "apps/comparison_strip.h"
#include "apps/denoised_image.h"
#include "apps/film_state.h"
#include "apps/interrupt.h"
#include "apps/render_job.h"
#include "apps/render_session.h"
#include "core/base/input_file.h"
#include "core/base/stop_request.h"
#include "core/image/image_io.h"
#include "core/scene/scene_loader.h"
#include "integrators/interface/integrator.h"

namespace pivol {

namespace fs = std::filesystem;

void add_compare_command(CLI::App& app, CompareCommandOptions& o) {
    CLI::App* cmd =
        app.add_subcommand("compare", "Error against time of several integrators on one scene, as a report");
    cmd->add_option("scene", o.scene, "Scene file: JSON or pbrt-v4 .pbrt")->required();
    cmd->add_option(
           "--integrators", o.integrators,
           with_default("Integrators to compare, of " + joined(integrator_names()) +
                            "; NAME+denoise measures NAME's images denoised (NFOR, the denoiser's time counted)",
                        compared_by_default_description()))
        ->delimiter(',');
    cmd->add_option("--reference", o.reference,
                    with_default("Reference EXR, or 'auto': render it with volpath (cached in the output folder by "
                                 "scene hash)",
                                 o.reference));
    cmd->add_option("--reference-budget", o.reference_budget,
                    with_default("Seconds for an 'auto' reference", "16 times the largest budget"))
        ->check(finite_number())
        ->check(CLI::Range(1e-3, 1e7));
    std::vector<std::string> budgets;
    for (double b : o.budgets) budgets.push_back(number_text(b));
    cmd->add_option("--budgets", o.budgets, with_default("Time budgets in seconds", joined(budgets)))
        ->delimiter(',')
        ->check(finite_number())
        ->check(CLI::Range(1e-3, 1e7));
    cmd->add_option("--out", o.out, with_default("Output folder", "out/compare/<scene name>"));
    add_film_size_options(*cmd, o.width, o.height);
    add_threads_option(*cmd, o.threads);
    cmd->add_option("--epsilon", o.epsilon, with_default("Epsilon of relMSE = mean (x-r)^2/(r+eps)^2", o.epsilon))
        ->check(finite_number())
        ->check(CLI::PositiveNumber);
    cmd->add_option("--exposure", o.exposure,
                    with_default("Exposure of the strip's previews in stops, or 'auto': the reference's 99th "
                                 "percentile at white",
                                 o.exposure))
        ->check(finite_number("auto"));
    cmd->add_option("-D,--define", o.defines, with_default("Override any scene value: json/pointer=value", "none"));
    add_max_memory_option(*cmd);
    cmd->add_flag("-q,--quiet", o.quiet, "No progress output");
    cmd->add_flag("--lenient", o.lenient,
                  "A pbrt-v4 scene: skip each directive of a feature pivol does not render, and ignore each parameter "
                  "it does not read, with a warning for each (docs/pbrt-scenes.md)");
}

namespace {

constexpr int k_max_spp = 1 << 24;

std::vector<std::string> overrides_of(const CompareCommandOptions& o) {
    std::vector<std::string> ov;
    if (o.width > 0) ov.push_back("/film/width=" + std::to_string(o.width));
    if (o.height > 0) ov.push_back("/film/height=" + std::to_string(o.height));
    ov.insert(ov.end(), o.defines.begin(), o.defines.end());
    return ov;
}

std::string budget_name(double seconds) { return number_text(seconds) + "s"; }

// "NAME+denoise": integrator NAME rendered with feature buffers, its image at each budget
// denoised (the denoiser's time added to the budget's) and measured as a curve of its own.
constexpr std::string_view k_denoised_suffix = "+denoise";
bool is_denoised(const std::string& name) {
    return name.size() > k_denoised_suffix.size() && name.ends_with(k_denoised_suffix);
}
std::string integrator_of(const std::string& name) {
    return is_denoised(name) ? name.substr(0, name.size() - k_denoised_suffix.size()) : name;
}

struct Reference {
    ImageRGB image;
    ReferenceInfo info;
};

// A failure that an MPI job's rank 0 has reported already (RenderJob::on_every_rank).
struct CompareFailed {
    int exit_code;
};

double reference_budget(const CompareCommandOptions& o) {
    return o.reference_budget > 0.0 ? o.reference_budget : 16.0 * o.budgets.back();
}

// The reference is the one render of compare that an MPI job shares: every rank renders part
// of it, rank 0 writes it to `path`. The integrators compared run on rank 0 alone, at equal time.
void render_reference(const CompareCommandOptions& o, RenderSession& session, double budget, RenderJob& job,
                      const std::string& path) {
    if (job.is_root() && !o.quiet)
        std::fprintf(stderr, "compare: rendering the reference (volpath, %g s) ...\n", budget);
    if (int code = job.on_every_rank("compare", [&] { session.prepare(); })) throw CompareFailed{code};
    RenderOptions ro;
    ro.spp = k_max_spp;
    ro.time_budget = budget;
    ro.seed = session.scene().seed + 1;  // independent of the compared volpath's samples
    ro.progress = !o.quiet;
    ro.stop = &stop_request_flag();
    if (!job.is_root()) return job.serve(session, ro);
    Film film(session.scene().film.width, session.scene().film.height);
    ro.run_pass = job.pass_runner(ro, film, stop_request_flag());
    const RenderResult r = session.render(ro, film);
    job.counters();
    if (!o.quiet && !job.summary().empty()) std::fprintf(stderr, "compare: reference: %s\n", job.summary().c_str());
    if (r.interrupted) throw StopRequested();
    write_film_exr(path, film, session.image_metadata(r, ro.seed), false);
}

// A volpath render for `budget` seconds, cached as reference_<hash>_<budget>.exr. In an MPI
// job every rank calls it, and only rank 0 gets the reference back.
Reference auto_reference(const CompareCommandOptions& o, const Scene& scene, const std::string& folder, double budget,
                         RenderJob& job) {
    RenderSession session(with_integrator(scene, "volpath"));
    const std::string name = "reference_" + session.scene().content_hash + "_" + budget_name(budget) + ".exr";
    const std::string path = folder + "/" + name;
    if (job.agree_on(!fs::exists(path)))
        render_reference(o, session, budget, job, path);
    else if (!o.quiet && job.is_root())
        std::fprintf(stderr, "compare: reusing the cached reference %s\n", path.c_str());
    if (!job.is_root()) return {};
    Reference ref{read_exr(path), {name, "", RGB(0.0), std::nullopt}};
    char desc[160];
    std::snprintf(desc, sizeof desc, "volpath, %d spp in %.0f s (seed + 1, so independent of the volpath compared)",
                  std::get<int>(ref.image.metadata.at("samplesPerPixel")),
                  std::get<float>(ref.image.metadata.at("renderTimeSeconds")));
    ref.info.description = desc;
    return ref;
}

Reference load_reference(const CompareCommandOptions& o, const Scene& scene, const std::string& folder,
                         RenderJob& job) {
    Reference ref;
    if (o.reference == "auto") {
        ref = auto_reference(o, scene, folder, reference_budget(o), job);
    } else {
        if (const auto problem = input_file_problem(o.reference))
            throw InputError(o.reference, "", "the reference image " + *problem);
        try {
            ref.image = read_exr(o.reference);
        } catch (const std::exception& e) {
            throw InputError(o.reference, "", e.what());
        }
        ref.info = {o.reference, "given on the command line", RGB(0.0), std::nullopt};
    }
    ref.info.mean = channel_means(ref.image.rgb);
    const std::string path = o.reference == "auto" ? folder + "/" + ref.info.path : o.reference;
    try {
        ref.info.noise = reference_noise(ref.image.rgb, read_exr(path, "variance.").rgb);
    } catch (const std::exception&) {  // no variance channels: noise unknown
    }
    return ref;
}

// `row` with the metrics of `image` against the reference.
ComparisonRow measured_row(ComparisonRow row, const std::vector<float>& image, const Reference& ref, double epsilon) {
    row.metrics = compare_images(image, ref.image.rgb, epsilon);
    for (int c = 0; c < 3; ++c)
        row.relative_bias[c] = ref.info.mean[c] > 0.0 ? row.metrics.mean_bias[c] / ref.info.mean[c] : 0.0;
    return row;
}

// One integrator: a progressive render for the largest budget; at the end of the first pass
// past each budget, the image is measured and written as <integrator>_<budget>.exr.
std::vector<ComparisonRow> compare_integrator(const CompareCommandOptions& o, const Scene& loaded,
                                              const std::string& name, const std::string& folder, const Reference& ref,
                                              std::vector<float>& final_image) {
    RenderSession session(with_integrator(loaded, integrator_of(name)));
    const Scene& scene = session.scene();
    if (scene.film.width != ref.image.width || scene.film.height != ref.image.height)
        throw InputError(o.reference, "",
                         "the reference is " + std::to_string(ref.image.width) + "x" +
                             std::to_string(ref.image.height) + ", the scene renders " +
                             std::to_string(scene.film.width) + "x" + std::to_string(scene.film.height));
    if (!o.quiet) std::fprintf(stderr, "compare: %s ...\n", name.c_str());
    session.prepare();
    Film film(scene.film.width, scene.film.height, is_denoised(name));
    RenderOptions ro;
    ro.spp = k_max_spp;
    ro.time_budget = o.budgets.back();
    ro.seed = scene.seed;
    ro.progress = false;
    ro.stop = &stop_request_flag();
    std::vector<ComparisonRow> rows;
    size_t next = 0;
    // A denoised variant keeps each budget's denoiser input and denoises after the render, so that
    // denoising takes none of the render's time budget; its rows add the denoiser's time.
    struct Kept {
        ComparisonRow row;
        ImageMetadata metadata;
        DenoiserInput input;
    };
    std::vector<Kept> kept;
    const RenderResult result = session.render(ro, film, [&](const RenderResult& r) {
        for (; next < o.budgets.size() && r.seconds >= o.budgets[next]; ++next) {
            const std::string image = name + "_" + budget_name(o.budgets[next]) + ".exr";
            const ImageMetadata metadata = session.image_metadata(r, session.scene().seed);
            const ComparisonRow row{name, o.budgets[next], r.seconds, session.prepare_seconds(), r.spp,
                                    {},   RGB(0.0),        image};
            if (is_denoised(name)) {
                kept.push_back({row, metadata, denoiser_input(film)});
                continue;
            }
            final_image = film.mean_rgb();
            write_film_exr(folder + "/" + image, film, metadata, false);
            rows.push_back(measured_row(row, final_image, ref, o.epsilon));
        }
    });
    if (result.interrupted) throw StopRequested();
    for (Kept& k : kept) {
        DenoisedImage denoised = write_denoised(k.input, {folder + "/" + k.row.image, "", 0.0}, k.metadata);
        final_image = std::move(denoised.image.values);
        k.row.render_seconds += denoised.seconds;
        rows.push_back(measured_row(k.row, final_image, ref, o.epsilon));
    }
    return rows;
}

void write_comparison(const CompareCommandOptions& opt, const Scene& scene, const std::string& folder, RenderJob& job);

// In an MPI job every rank loads the scene, and all go on only if all could; the other ranks
// then help with the reference and are done.
int compare(const CompareCommandOptions& o, RenderJob& job) {
    CompareCommandOptions opt = o;
    std::sort(opt.budgets.begin(), opt.budgets.end());
    const std::string folder = opt.out.empty() ? "out/compare/" + fs::path(o.scene).stem().string() : opt.out;
    std::optional<tbb::global_control> limit;
    if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(o.threads));
    std::optional<Scene> scene;
    if (int code = job.on_every_rank("compare", [&] {
            if (opt.budgets.empty()) throw InputError(o.scene, "", "--budgets is empty");
            std::error_code ec;
            if (job.is_root()) fs::create_directories(folder, ec);
            if (job.is_root() && (ec || !fs::is_directory(folder)))
                throw InputError(folder, "", "cannot create the output folder: " + ec.message());
            // Loaded once: every integrator's session (and each one's check, here, before any
            // render) starts from this scene without reading its files again.
            scene.emplace(load_scene(o.scene, overrides_of(opt), "", o.lenient));
            if (opt.integrators.empty()) opt.integrators = compared_by_default(*scene);
            for (const std::string& name : opt.integrators)
                RenderSession check(with_integrator(*scene, integrator_of(name)));
        }))
        return code;

    install_interrupt_handlers();
    try {
        if (!job.is_root()) {
            if (opt.reference == "auto") auto_reference(opt, *scene, folder, reference_budget(opt), job);
            return 0;
        }
        write_comparison(opt, *scene, folder, job);
    } catch (const StopRequested&) {  // nothing more is written: no reference cached, no report
        std::fprintf(stderr, "compare: interrupted; the images finished so far are in %s, no report was written\n",
                     folder.c_str());
        return 130;
    } catch (const CompareFailed& failed) {
        return failed.exit_code;
    }
    return 0;
}

// Renders the reference and every integrator, then writes the strip, the tables, the plot
// and the report.
void write_comparison(const CompareCommandOptions& opt, const Scene& scene, const std::string& folder, RenderJob& job) {
    const Reference ref = load_reference(opt, scene, folder, job);
    Comparison c;
    c.scene_file = opt.scene;
    c.scene_hash = with_integrator(scene, "volpath").content_hash;
    c.machine = describe_machine();
    c.threads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    c.width = ref.image.width;
    c.height = ref.image.height;
    c.epsilon = opt.epsilon;
    c.reference = ref.info;
    std::vector<std::vector<float>> finals(opt.integrators.size());
    for (size_t i = 0; i < opt.integrators.size(); ++i) {
        std::vector<ComparisonRow> rows = compare_integrator(opt, scene, opt.integrators[i], folder, ref, finals[i]);
        c.rows.insert(c.rows.end(), rows.begin(), rows.end());
    }

    std::vector<StripPanel> panels;
    for (size_t i = 0; i < opt.integrators.size(); ++i)
        panels.push_back({opt.integrators[i] + ", " + budget_name(opt.budgets.back()), &finals[i]});
    StripSettings strip;
    strip.exposure = opt.exposure == "auto" ? auto_exposure(ref.image.rgb) : std::stod(opt.exposure);
    char stops[32];
    std::snprintf(stops, sizeof stops, "%+.2f", strip.exposure);
    strip.epsilon = opt.epsilon;
    c.strip = "strip.png";
    c.strip_description = "Top: the reference and each integrator after " + budget_name(opt.budgets.back()) +
                          " (sRGB previews, exposure " + stops +
                          " stops). Bottom: each one's relative error "
                          "|x - r| / (r + epsilon), mean of R, G, B, in false colour from 0 (black) to 1 or more "
                          "(pale yellow).";
    write_comparison_strip(folder + "/" + c.strip, c.width, c.height, ref.image.rgb, panels, strip);
    write_results_csv(folder + "/results.csv", c);
    write_results_json(folder + "/results.json", c);
    std::string plot_note;
    const bool plotted = plot_error_vs_time(folder, c, plot_note);
    if (!plotted) std::fprintf(stderr, "pivol: warning: no plot: %s\n", plot_note.c_str());
    write_report_markdown(folder + "/report.md", c, plotted, plot_note);
    write_report_page(folder, c, ref.image.rgb);
    std::printf("wrote %s/report.md and report.html (results.csv, results.json, %s%s, report_data/)\n", folder.c_str(),
                plotted ? "error_vs_time.png, " : "", c.strip.c_str());
}

}  // namespace

int run_compare_command(const CompareCommandOptions& o) {
    return run_as_job("compare", [&](RenderJob& job) { return compare(o, job); });
}

}  // namespace pivol
