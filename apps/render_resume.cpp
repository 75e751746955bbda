// Continuing an interrupted render.
#include "apps/render_resume.h"

#include <filesystem>

#include "apps/film_state.h"
#include "core/base/error.h"

namespace pivol {

namespace fs = std::filesystem;

namespace {

double stored_seconds(const ImageMetadata& metadata) {
    const auto t = metadata.find("renderTimeSeconds");
    return t == metadata.end() ? 0.0 : std::get<float>(t->second);
}

}  // namespace

std::string partial_path(const std::string& output) {
    const fs::path p(output);
    return (p.parent_path() / (p.stem().string() + ".partial" + p.extension().string())).string();
}

ResumedFilm load_resumed_film(const std::string& path, const Scene& scene, int spp) {
    if (!fs::is_regular_file(path)) throw InputError(path, "", "the image to resume does not exist");
    StoredFilm stored{Film(0, 0), {}};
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
