// Merging sample-range parts of one image.
#include "apps/merge_command.h"

#include <algorithm>
#include <filesystem>

#include "apps/command_errors.h"
#include "apps/command_line.h"
#include "apps/film_state.h"
#include "apps/sample_ranges.h"
#include "core/base/error.h"
#include "core/base/input_file.h"
#include "core/base/path_identity.h"
#include "core/image/image_io.h"

namespace pivol {

void add_merge_command(CLI::App& app, MergeCommandOptions& o) {
    CLI::App* cmd = app.add_subcommand(
        "merge", "Combine the parts written by `render --samples A:B` into the image one run would give");
    cmd->add_option("parts", o.parts, "Part EXRs of one image (disjoint sample ranges)")->required();
    cmd->add_option("-o,--output", o.output, "Merged EXR (keeps the state, so merges can be merged again)")->required();
    cmd->add_option("--png", o.png, with_default("Also write an sRGB preview here (exposure 0)", "none"));
}

namespace {

// Header fields every part of one image shares: what makes their samples the same image's.
constexpr const char* k_shared_fields[] = {"pivol:sceneHash", "pivol:seed", "pivol:integrator", "pivol:parameters"};

// Before any part is combined: the right extension, no part's file (or the other output), and a
// folder that exists (or is created).
void check_output_path(const std::string& path, const std::string& extension, const std::string& option,
                       const std::vector<RoleOfFile>& taken) {
    if (image_extension(path) != extension) throw InputError(option, "", "\"" + path + "\" must end in " + extension);
    if (const auto problem = replaced_file_problem(path, taken)) throw InputError(option, "", *problem);
    try {
        prepare_output_file(path);
    } catch (const std::exception& e) {
        throw InputError(option, "", e.what());
    }
}

struct Part {
    std::string path;
    StoredFilm stored;
    SampleRange range;
};

Part read_part(const std::string& path) {
    if (const auto problem = input_file_problem(path)) throw InputError(path, "", "the part " + *problem);
    Part part{path, {Film(0, 0), {}, {}}, {}};
    try {
        part.stored = read_film_state(path);
    } catch (const std::exception& e) {
        throw InputError(path, "", std::string(e.what()) + " (a part is written by `pivol render --samples A:B`)");
    }
    if (!part.stored.metadata.count("pivol:samples") || part.stored.ranges.size() != 1)
        throw InputError(path, "pivol:samples",
                         "is not a part of `render --samples A:B` (header: \"" +
                             metadata_text(part.stored.metadata, "pivol:samples") + "\")");
    part.range = part.stored.ranges.front();
    const Film& f = part.stored.film;
    if (f.min_taken() != part.range.end || f.max_taken() != part.range.end)
        throw InputError(path, "",
                         "is incomplete: its pixels stopped between samples " + std::to_string(f.min_taken()) +
                             " and " + std::to_string(f.max_taken()) + " of " + sample_ranges_text({part.range}) +
                             " (finish it with --resume)");
    return part;
}

void check_belongs(const Part& part, const Part& first) {
    const Film &f = part.stored.film, &g = first.stored.film;
    if (f.width() != g.width() || f.height() != g.height())
        throw InputError(part.path, "",
                         "is " + std::to_string(f.width()) + "x" + std::to_string(f.height()) + ", " + first.path +
                             " is " + std::to_string(g.width()) + "x" + std::to_string(g.height()));
    if (f.has_features() != g.has_features())
        throw InputError(
            part.path, "",
            f.has_features()
                ? "holds feature buffers (state.feature*) and " + first.path + " does not: not parts of one image"
                : "lacks the feature buffers (state.feature*) that " + first.path + " holds: not parts of one image");
    for (const char* key : k_shared_fields)
        if (metadata_text(part.stored.metadata, key) != metadata_text(first.stored.metadata, key))
            throw InputError(part.path, key,
                             "\"" + metadata_text(part.stored.metadata, key) + "\" differs from " + first.path +
                                 "'s \"" + metadata_text(first.stored.metadata, key) + "\": not parts of one image");
}

int merge(const MergeCommandOptions& o) {
    std::vector<Part> parts;
    for (const std::string& path : o.parts) {
        parts.push_back(read_part(path));
        check_belongs(parts.back(), parts.front());
    }
    std::sort(parts.begin(), parts.end(), [](const Part& a, const Part& b) { return a.range < b.range; });
    for (size_t i = 1; i < parts.size(); ++i)
        if (parts[i].range.first < parts[i - 1].range.end)
            throw InputError(parts[i].path, "pivol:samples",
                             "samples " + sample_ranges_text({parts[i].range}) + " overlap " + parts[i - 1].path +
                                 "'s " + sample_ranges_text({parts[i - 1].range}));
    std::vector<RoleOfFile> taken;
    for (const std::string& path : o.parts) taken.push_back({path, "a part being merged"});
    check_output_path(o.output, ".exr", "--output", taken);
    taken.push_back({o.output, "the merged EXR"});
    if (!o.png.empty()) check_output_path(o.png, ".png", "--png", taken);

    Film merged = parts.front().stored.film;
    std::vector<SampleRange> ranges = {parts.front().range};
    int samples = int(parts.front().range.end - parts.front().range.first);
    float seconds = 0.0f;
    for (size_t i = 0; i < parts.size(); ++i) {
        if (i > 0) {
            merged.merge(parts[i].stored.film);
            if (ranges.back().end == parts[i].range.first)
                ranges.back().end = parts[i].range.end;
            else
                ranges.push_back(parts[i].range);
            samples += int(parts[i].range.end - parts[i].range.first);
        }
        if (const auto it = parts[i].stored.metadata.find("renderTimeSeconds"); it != parts[i].stored.metadata.end())
            if (const float* s = std::get_if<float>(&it->second)) seconds += *s;
    }
    ImageMetadata meta = parts.front().stored.metadata;
    meta["pivol:samples"] = sample_ranges_text(ranges);
    meta["samplesPerPixel"] = samples;
    meta["renderTimeSeconds"] = seconds;  // summed over the parts: the work, not the wall time
    meta["pivol:mergedParts"] = int(parts.size());
    write_film_exr(o.output, merged, meta, true);
    if (!o.png.empty()) write_png(o.png, merged.width(), merged.height(), merged.mean_rgb(), 0.0);
    std::printf("wrote %s (%zu parts, samples %s)\n", o.output.c_str(), parts.size(),
                sample_ranges_text(ranges).c_str());
    return 0;
}

}  // namespace

int run_merge_command(const MergeCommandOptions& o) {
    return run_reporting_errors("merge", [&] { return merge(o); });
}

}  // namespace pivol
