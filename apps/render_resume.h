// `pivol render --resume OUT.partial.exr`: the film an interrupted render saved, checked
// against the scene it is to continue, and the partial file's removal once the render it
// held has been completed.
#pragma once
#include <string>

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
// render state, another scene's or seed's image, another resolution, or more samples than `spp`.
ResumedFilm load_resumed_film(const std::string& path, const Scene& scene, int spp);

// Removes the partial image once the render it held has been written to `output` in full,
// unless the two are the same file.
void remove_resumed_partial(const std::string& partial, const std::string& output);

}  // namespace pivol
