// `pivol render --resume OUT.partial.exr`: the film an interrupted render saved, checked
// against the scene it is to continue, and the partial file's removal once the render it
// held has been completed.
#pragma once
#include <optional>
#include <string>

#include "apps/sample_ranges.h"
#include "core/image/film.h"
#include "core/scene/scene.h"

namespace pivol {

// out/cloud.exr -> out/cloud.partial.exr: where an interrupted render keeps its samples.
std::string partial_path(const std::string& output);

struct ResumedFilm {
    Film film;
    double earlier_seconds = 0.0;  // the render time the partial image recorded
    int spp = 0;                   // samples every pixel held already
};

// Throws InputError (naming the file and the header field) for a missing file, a file without
// render state (or a damaged one, film_state.h), another scene's or seed's image, another
// resolution, more samples than `spp`, or other samples than the render asks for: a part
// (`--samples A:B`) resumes only as a part from the same A, a whole render only as a whole one,
// and a merge of parts not at all. `part`: the --samples range asked for, if any.
ResumedFilm load_resumed_film(const std::string& path, const Scene& scene, int spp,
                              const std::optional<SampleRange>& part);

// Removes the partial image once the render it held has been written to `output` in full,
// unless the two are the same file.
void remove_resumed_partial(const std::string& partial, const std::string& output);

}  // namespace pivol
