// Continuing an interrupted render.
#include "apps/render_resume.h"

#include <filesystem>

#include "apps/film_state.h"
#include "core/base/error.h"
#include "core/base/input_file.h"

namespace pivol {

namespace fs = std::filesystem;

namespace {

double stored_seconds(const ImageMetadata& metadata) {
    const auto t = metadata.find("renderTimeSeconds");
    return t == metadata.end() ? 0.0 : std::get<float>(t->second);
}

// The samples the stored film holds must be the start of those the render asks for.
void check_same_samples(const std::string& path, const StoredFilm& stored, const std::optional<SampleRange>& part) {
    const bool stored_part = stored.metadata.count("pivol:samples") > 0;
    const std::string held = sample_ranges_text(stored.ranges);
    if (stored.ranges.size() > 1 || stored.metadata.count("pivol:mergedParts"))
        throw InputError(path, "pivol:samples",
                         "is a merge of parts (samples " + held + "); only one render's image can be resumed");
    if (stored_part && !part)
        throw InputError(path, "pivol:samples",
                         "holds samples " + held + " of a part; resume it with the same --samples");
    if (!stored_part && part)
        throw InputError(path, "pivol:samples",
                         "holds a whole render's samples, not a part's; resume it without --samples");
    if (part && stored.ranges.front().first != part->first)
        throw InputError(
            path, "pivol:samples",
            "holds samples " + held + ", not the start of the samples " + sample_ranges_text({*part}) + " asked for");
}

}  // namespace

std::string partial_path(const std::string& output) {
    const fs::path p(output);
    return (p.parent_path() / (p.stem().string() + ".partial" + p.extension().string())).string();
}

ResumedFilm load_resumed_film(const std::string& path, const Scene& scene, int spp,
                              const std::optional<SampleRange>& part) {
    if (const auto problem = input_file_problem(path)) throw InputError(path, "", "the image to resume " + *problem);
    StoredFilm stored{Film(0, 0), {}, {}};
    try {
        stored = read_film_state(path);
    } catch (const std::exception& e) {
        throw InputError(path, "", std::string(e.what()) + " (only OUT.partial.exr files of pivol can be resumed)");
    }
    const auto hash = stored.metadata.find("pivol:sceneHash");
    const std::string stored_hash = hash == stored.metadata.end() ? "" : std::get<std::string>(hash->second);
    if (stored_hash != scene.content_hash)
        throw InputError(path, "pivol:sceneHash",
                         "was rendered from a different scene, overrides or seed (hash " + stored_hash + ", now " +
                             scene.content_hash + ")");
    if (stored.film.width() != scene.film.width || stored.film.height() != scene.film.height)
        throw InputError(path, "", "its resolution differs from the scene's");
    check_same_samples(path, stored, part);
    if (stored.film.has_features() != scene.film.aovs)
        throw InputError(path, "",
                         std::string("was rendered ") + (scene.film.aovs ? "without" : "with") +
                             " feature buffers; resume it " + (scene.film.aovs ? "without" : "with") +
                             " --aovs (film.aovs " + (scene.film.aovs ? "false" : "true") + ")");
    if (stored.film.max_taken() > uint32_t(spp))
        throw InputError(path, "samplesPerPixel",
                         "already holds up to " + std::to_string(stored.film.max_taken()) +
                             " samples per pixel, more than the " + std::to_string(spp) + " requested");
    const int held = int(stored.film.min_taken());
    return {std::move(stored.film), stored_seconds(stored.metadata), held};
}

void remove_resumed_partial(const std::string& partial, const std::string& output) {
    std::error_code ec;
    if (fs::equivalent(partial, output, ec)) return;
    fs::remove(partial, ec);  // a partial that stays behind costs disk space, not correctness
}

}  // namespace pivol
