// Renders a scene given as JSON text in-process, for statistical tests of integrators, through
// the RenderSession that `pivol render` uses.
#pragma once
#include <memory>
#include <string>

#include "apps/render_session.h"
#include "core/scene/scene_loader.h"

namespace pivol::test {

// A scene prepared as `pivol render` prepares it: the same RenderSession.
using PreparedScene = std::unique_ptr<RenderSession>;

// `file` anchors the scene's relative paths (meshes, grids).
inline PreparedScene prepare_scene(const std::string& json_text, const std::string& file = "test.json") {
    auto session = std::make_unique<RenderSession>(parse_scene(json_text, file));
    session->prepare();
    return session;
}

inline Film render_film(const PreparedScene& r, uint64_t seed = 0) {
    Film film(r->scene().film.width, r->scene().film.height, r->scene().film.aovs);
    RenderOptions o;
    o.spp = r->scene().film.spp;
    o.seed = seed;
    o.progress = false;
    r->render(o, film);
    return film;
}

// Mean over all pixels of one channel and its standard error (pixels are independent).
struct Estimate {
    double mean, standard_error;
};
inline Estimate image_mean(const Film& f, int channel) {
    double sum = 0.0, var = 0.0;
    const double n = double(f.width()) * f.height();
    for (int y = 0; y < f.height(); ++y)
        for (int x = 0; x < f.width(); ++x) {
            sum += f.mean(x, y)[channel];
            var += f.variance_of_mean(x, y)[channel];
        }
    return {sum / n, std::sqrt(var) / n};
}

}  // namespace pivol::test
