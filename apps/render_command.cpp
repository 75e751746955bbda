// `pivol render`: parse the scene, build only what it needs, render, write EXR (+ PNG).
#include "apps/render_command.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "accel/scene_accel.h"
#include "apps/command_line.h"
#include "apps/denoised_image.h"
#include "apps/film_state.h"
#include "apps/interrupt.h"
#include "apps/render_job.h"
#include "apps/render_outputs.h"
#include "apps/render_resume.h"
#include "apps/render_session.h"
#include "apps/sample_ranges.h"
#include "core/base/memory_budget.h"
#include "core/base/stats.h"
#include "core/base/stop_request.h"
#include "core/image/image_io.h"
#include "core/scene/scene_loader.h"

namespace pivol {

namespace fs = std::filesystem;

namespace {
// Every integrator's parameters with their defaults, for the end of `render --help`.
std::string integrator_parameters_help() {
    std::string text = "Integrator parameters (set with -D /integrator/NAME=VALUE; docs/integrators.md explains each):";
    for (const std::string& name : integrator_names()) {
        text += "\n  " + name + ":";
        for (const ParameterDescription& p : integrator_parameters(name)) text += " " + p.name + "=" + p.default_value;
    }
    return text;
}
}  // namespace

void add_render_command(CLI::App& app, RenderCommandOptions& o) {
    CLI::App* cmd = app.add_subcommand("render", "Render a scene to a linear EXR (and optional PNG preview)");
    cmd->footer(integrator_parameters_help());
    cmd->add_option("scene", o.scene, "Scene file: JSON (docs/scene-format.md) or pbrt-v4 .pbrt (docs/pbrt-scenes.md)")
        ->required();
    cmd->add_option("-o,--output", o.output,
                    with_default("Output EXR, or a .png: that preview with the EXR beside it; the scene's PNG "
                                 "preview moves beside it",
                                 "the scene's film.output"));
    CLI::Option* png = cmd->add_option(
        "--png", o.png, with_default("Also write an sRGB PNG preview here", "the scene's film.png, or beside -o"));
    cmd->add_flag("--no-png", o.no_png, "Write no PNG preview")->excludes(png);
    cmd->add_option("--integrator", o.integrator,
                    with_default("Integrator: " + joined(integrator_names()), "the scene's integrator.type"));
    CLI::Option* spp =
        cmd->add_option("--spp", o.spp,
                        with_default("Samples per pixel", "the scene's film.spp; 2^24 with a time budget"))
            ->check(whole_number())
            ->check(CLI::Range(1, 1 << 24));
    CLI::Option* budget =
        cmd->add_option("--time-budget", o.time_budget,
                        with_default("Render progressively until this many seconds have passed (the spp cap is then "
                                     "2^24 unless --spp)",
                                     "none: --spp in one pass"))
            ->check(finite_number())
            ->check(CLI::Range(1e-3, 1e7));
    CLI::Option* snapshots =
        cmd->add_option("--snapshots", o.snapshots,
                        with_default("Write the image as OUT_<t>s.exr at each of these moments (seconds) of one "
                                     "progressive run; the time budget defaults to the last one",
                                     "none"))
            ->delimiter(',')
            ->check(finite_number())
            ->check(CLI::Range(1e-3, 1e7));
    add_film_size_options(*cmd, o.width, o.height);
    cmd->add_option("--exposure", o.exposure,
                    with_default("Exposure of the PNG preview in stops, or 'auto': the 99th percentile at white",
                                 "the scene's film.exposure"))
        ->check(finite_number("auto"));
    add_threads_option(*cmd, o.threads);
    cmd->add_option("--tile-size", o.tile_size, with_default("Tile edge in pixels", o.tile_size))
        ->check(whole_number())
        ->check(CLI::Range(1, 4096));
    cmd->add_option("--seed", o.seed, with_default("Random seed", "the scene's seed"))
        ->check(whole_number())
        ->check(CLI::Range(0ll, 2147483647ll));
    cmd->add_option("-D,--define", o.defines,
                    with_default("Override any scene value: json/pointer=value, e.g. media/0/g=0.8", "none"));
    CLI::Option* noise =
        cmd->add_option(
               "--noise-threshold", o.noise_threshold,
               with_default(
                   "Adaptive sampling: a 4x4 block of pixels stops taking samples once every "
                   "pixel's estimated relative error (standard error over the mean) is below this, after at least 16 "
                   "samples; 0 turns it off",
                   "the scene's film.noise_threshold, 0"))
            ->check(finite_number())
            ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--resume", o.resume,
                    with_default("Continue the interrupted render saved in this OUT.partial.exr (same scene, options "
                                 "and seed) to the requested spp; the result equals an uninterrupted render bit for "
                                 "bit",
                                 "none"));
    cmd->add_option("--samples", o.samples,
                    with_default("Render only sample indices [A, B) of every pixel (A:B) and keep the film's state "
                                 "in the EXR: parts of one image for `pivol merge`",
                                 "all of 0:spp"))
        ->check(CLI::Validator(
            [](const std::string& text) {
                return parse_sample_ranges(text) && parse_sample_ranges(text)->size() == 1
                           ? std::string()
                           : "expected A:B with 0 <= A < B <= 16777216, got \"" + text + "\"";
            },
            "A:B"))
        ->excludes(spp)
        ->excludes(budget)
        ->excludes(snapshots)
        ->excludes(noise);
    cmd->add_flag("--aovs", o.aovs,
                  "Write the feature buffers in the EXR beside the colour: albedo.R/G/B, normal.X/Y/Z and Z of each "
                  "camera ray's first hit, and the half images even.R/G/B, odd.R/G/B (film.aovs)");
    cmd->add_flag("--denoise", o.denoise,
                  "Also write OUT.denoised.exr (and its PNG) by NFOR, from the feature buffers (implies --aovs; "
                  "film.denoise); OUT.exr stays the unbiased image");
    cmd->add_flag("-q,--quiet", o.quiet, "No progress or statistics");
    cmd->add_flag("--lenient", o.lenient,
                  "A pbrt-v4 scene: skip each directive of a feature pivol does not render, and ignore each parameter "
                  "it does not read, with a warning for each (docs/pbrt-scenes.md)");
    cmd->add_flag("--keep-nonfinite", o.keep_nonfinite,
                  "Write the image even if some pixels are not finite as 32-bit floats (otherwise exit 1, "
                  "writing nothing)");
    add_max_memory_option(*cmd);
}

namespace {

std::vector<std::string> collect_overrides(const RenderCommandOptions& o) {
    std::vector<std::string> ov;
    if (o.spp > 0) ov.push_back("/film/spp=" + std::to_string(o.spp));
    if (o.width > 0) ov.push_back("/film/width=" + std::to_string(o.width));
    if (o.height > 0) ov.push_back("/film/height=" + std::to_string(o.height));
    if (o.seed >= 0) ov.push_back("/seed=" + std::to_string(o.seed));
    if (o.aovs || o.denoise) ov.push_back("/film/aovs=true");
    if (o.denoise) ov.push_back("/film/denoise=true");
    if (o.noise_threshold >= 0.0) ov.push_back("/film/noise_threshold=" + number_text(o.noise_threshold));
    if (!o.exposure.empty() && o.exposure != "auto")
        ov.push_back("/film/exposure=" + number_text(std::stod(o.exposure)));
    ov.insert(ov.end(), o.defines.begin(), o.defines.end());
    return ov;
}

// `resumed_spp`: the samples per pixel the film held before this run; the counts and rates
// are this run's alone.
// `c`: the counters of every process of the job; `job_summary`: how the work was shared.
void print_statistics(const BuildLog& log, const RenderResult& result, int resumed_spp, const RenderCounters& c,
                      const std::string& job_summary) {
    std::fprintf(stderr, "Built:\n");
    if (log.records.empty()) std::fprintf(stderr, "  nothing (no BVH, grid or light cache needed)\n");
    for (const BuildRecord& r : log.records)
        std::fprintf(stderr, "  %-12s %-44s %8.3f s  %s\n", r.part.c_str(), r.detail.c_str(), r.seconds,
                     human_bytes(r.bytes).c_str());
    char resumed[64] = "", spp[96];
    if (resumed_spp > 0) std::snprintf(resumed, sizeof resumed, " (%d of them resumed)", resumed_spp);
    if (result.max_spp > result.spp)
        std::snprintf(spp, sizeof spp, "%d to %d spp (mean %.1f, adaptive)", result.spp, result.max_spp,
                      result.mean_spp);
    else
        std::snprintf(spp, sizeof spp, "%d spp", result.spp);
    std::fprintf(stderr,
                 "Render: %.3f s wall, %s%s in %d pass(es), %d threads, %llu samples taken, %.3g samples/s, "
                 "%llu rays, %llu point queries, %llu medium lookups, %llu samples discarded (NaN/Inf/negative)\n",
                 result.seconds, spp, resumed, result.passes, result.threads, (unsigned long long)c.camera_samples,
                 double(c.camera_samples) / std::max(result.seconds, 1e-9), (unsigned long long)c.rays,
                 (unsigned long long)c.point_queries, (unsigned long long)c.medium_lookups,
                 (unsigned long long)c.discarded_samples);
    if (c.truncated_rays > 0)
        std::fprintf(stderr,
                     "Warning: %llu rays met more than %d boundary crossings and were cut short there (biased; "
                     "a pathological mesh?)\n",
                     (unsigned long long)c.truncated_rays, k_max_crossings_per_ray);
    if (c.path_cap_hits > 0)
        std::fprintf(stderr, "Warning: %llu paths reached the safety cap of 1e6 vertices and were cut short (biased)\n",
                     (unsigned long long)c.path_cap_hits);
    if (!job_summary.empty()) std::fprintf(stderr, "%s\n", job_summary.c_str());
}

RenderOptions render_options(const RenderCommandOptions& o, const Scene& scene, const std::vector<double>& snapshots,
                             const std::optional<SampleRange>& samples) {
    RenderOptions ro;
    ro.time_budget = o.time_budget > 0.0 ? o.time_budget : (snapshots.empty() ? 0.0 : snapshots.back());
    ro.spp = samples ? int(samples->end) : ro.time_budget > 0.0 && o.spp == 0 ? (1 << 24) : scene.film.spp;
    ro.tile_size = o.tile_size;
    ro.seed = scene.seed;
    ro.noise_threshold = scene.film.noise_threshold;
    ro.progress = !o.quiet;
    ro.stop = &stop_request_flag();
    return ro;
}

// Keeps what was rendered beside the requested output, which stays untouched.
int save_interrupted(const RenderOutputs& out, const Film& film, ImageMetadata meta, double seconds) {
    const std::string& partial = out.partial;
    meta["pivol:partial"] = 1;
    write_film_exr(partial, film, meta, true);
    std::fprintf(stderr,
                 "pivol: interrupted after %.2f s; the samples so far are in %s (continue with the same "
                 "command and --resume %s)\n",
                 seconds, partial.c_str(), partial.c_str());
    return 130;
}

// Pixels whose mean or variance is Inf or NaN as the EXR's 32-bit floats: what every sample
// being finite in double precision does not rule out (values or squares beyond 3.4e38).
size_t nonfinite_pixels(const Film& film) {
    const std::vector<float> mean = film.mean_rgb(), variance = film.variance_rgb();
    size_t n = 0;
    for (size_t i = 0; i < mean.size(); i += 3)
        n += !(std::isfinite(mean[i]) && std::isfinite(mean[i + 1]) && std::isfinite(mean[i + 2]) &&
               std::isfinite(variance[i]) && std::isfinite(variance[i + 1]) && std::isfinite(variance[i + 2]));
    return n;
}

// A part (--samples) keeps its state for `pivol merge`. The previews' exposure is the scene's,
// or with "auto" the one that puts the unbiased image's 99th percentile at white; the denoised
// preview takes the same, so that the two compare.
void write_outputs(const RenderOutputs& out, const Film& film, const ImageMetadata& meta, const std::string& exposure,
                   double scene_exposure, bool part, bool quiet) {
    write_film_exr(out.exr, film, meta, part);
    const std::vector<float> mean =
        out.png.empty() && out.denoised_png.empty() ? std::vector<float>{} : film.mean_rgb();
    const double stops = exposure == "auto" && !mean.empty() ? auto_exposure(mean) : scene_exposure;
    if (!out.png.empty()) write_png(out.png, film.width(), film.height(), mean, stops);
    if (out.denoised_exr.empty()) return;
    const double seconds =
        write_denoised(denoiser_input(film), {out.denoised_exr, out.denoised_png, stops}, meta).seconds;
    if (!quiet) std::fprintf(stderr, "Denoise: %.3f s (NFOR)\n", seconds);
}

// In an MPI job every rank loads and prepares the scene, and all go on only if all of them
// could; rank 0 alone checks the outputs and the image to resume, renders its share and
// writes; the others render what it hands out.
int render(const RenderCommandOptions& o, RenderJob& job) {
    std::optional<RenderSession> loaded;
    if (int code = job.on_every_rank(
            "render", [&] { loaded.emplace(load_scene(o.scene, collect_overrides(o), o.integrator, o.lenient)); }))
        return code;
    RenderSession& session = *loaded;
    const Scene& scene = session.scene();
    std::vector<double> snapshots = o.snapshots;
    std::sort(snapshots.begin(), snapshots.end());
    std::optional<SampleRange> samples;
    if (!o.samples.empty()) samples = parse_sample_ranges(o.samples)->front();
    RenderOptions ro = render_options(o, scene, snapshots, samples);
    if (ro.noise_threshold > 0.0 && (samples || launched_ranks() > 1))
        throw InputError(scene.file, "/film/noise_threshold",
                         std::string("adaptive sampling decides from all of a pixel's samples on one process; it "
                                     "cannot render ") +
                             (samples ? "a part (--samples)" : "under MPI") + " (set it to 0)");
    RenderOutputs out;
    std::optional<ResumedFilm> start;
    if (int code = job.on_every_rank("render", [&] {
            if (!job.is_root()) return;
            out = resolve_render_outputs(scene, {o.output, o.png, o.no_png}, snapshots);
            start.emplace(o.resume.empty() ? ResumedFilm{Film(scene.film.width, scene.film.height, scene.film.aovs)}
                                           : load_resumed_film(o.resume, scene, ro.spp, samples));
            if (samples && o.resume.empty()) start->film.start_at_sample(samples->first);
            prepare_render_outputs(scene, out, o.resume);  // the last check, as it creates folders
        }))
        return code;
    std::optional<tbb::global_control> limit;
    if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(o.threads));
    reset_counters();
    install_interrupt_handlers();  // preparation polls the stop request too
    if (int code = job.on_every_rank("render", [&] { session.prepare(); })) return code;
    if (!job.is_root()) {
        job.serve(session, ro);
        return 0;
    }
    Film& film = start->film;
    ro.run_pass = job.pass_runner(ro, film, stop_request_flag());
    // Snapshots: the film as it stands after the first pass that ends past each moment.
    size_t next_snapshot = 0;
    auto write_snapshots = [&](const RenderResult& r) {
        for (; next_snapshot < snapshots.size() && r.seconds >= snapshots[next_snapshot]; ++next_snapshot)
            write_film_exr(out.snapshots[next_snapshot], film,
                           session.image_metadata(r, scene.seed, start->earlier_seconds), false);
    };
    const RenderResult result =
        session.render(ro, film, snapshots.empty() ? PassCallback() : PassCallback(write_snapshots));
    const RenderCounters counters = job.counters();

    ImageMetadata meta = session.image_metadata(result, scene.seed, start->earlier_seconds);
    if (samples) meta["pivol:samples"] = sample_ranges_text({*samples});
    if (result.interrupted) return save_interrupted(out, film, meta, result.seconds);
    if (samples) meta["samplesPerPixel"] = int(samples->end - samples->first);
    if (const size_t bad = nonfinite_pixels(film); bad > 0) {
        std::fprintf(stderr,
                     "pivol: %zu of the image's %d pixels are not finite as 32-bit floats (a light or "
                     "medium far beyond ordinary values)%s\n",
                     bad, film.width() * film.height(),
                     o.keep_nonfinite ? "; written as asked (--keep-nonfinite)"
                                      : "; nothing was written (--keep-nonfinite writes it anyway)");
        if (!o.keep_nonfinite) return 1;
    }
    write_outputs(out, film, meta, o.exposure, scene.film.exposure, samples.has_value(), o.quiet);
    if (!o.resume.empty()) remove_resumed_partial(o.resume, out.exr);
    if (!o.quiet) print_statistics(session.log(), result, start->spp, counters, job.summary());
    std::printf("wrote %s%s%s\n", out.exr.c_str(), out.png.empty() ? "" : " and ", out.png.c_str());
    if (!out.denoised_exr.empty())
        std::printf("wrote %s%s%s\n", out.denoised_exr.c_str(), out.denoised_png.empty() ? "" : " and ",
                    out.denoised_png.c_str());
    return 0;
}

}  // namespace

int run_render_command(const RenderCommandOptions& o) {
    return run_as_job("render", [&](RenderJob& job) { return render(o, job); });
}

}  // namespace pivol
