// Renders a scene given as JSON text in-process, for statistical tests of integrators.
#pragma once
#include <memory>
#include <string>

#include "core/render/render_loop.h"
#include "core/scene/scene_loader.h"
#include "integrators/integrator.h"

namespace pivol::test {

struct PreparedScene {
    Scene scene;
    std::unique_ptr<SceneAccel> accel;
    std::unique_ptr<Integrator> integrator;
};

// `file` anchors the scene's relative paths (meshes, grids).
inline PreparedScene prepare_scene(const std::string& json_text, const std::string& file = "test.json") {
    PreparedScene r{parse_scene(json_text, file), nullptr, nullptr};
    r.accel = std::make_unique<SceneAccel>(r.scene);
    r.integrator = create_integrator(r.scene.integrator, r.scene.file);
    BuildLog log;
    r.integrator->prepare({r.scene, *r.accel, log});
    return r;
}

inline Film render_film(const PreparedScene& r, uint64_t seed = 0) {
    Film film(r.scene.film.width, r.scene.film.height);
    RenderOptions o;
    o.spp = r.scene.film.spp;
    o.seed = seed;
    o.progress = false;
    render_image(
        Camera(r.scene.camera, film.width(), film.height()),
        [&](const Ray& ray, SampleStream& s) { return r.integrator->radiance(ray, s); }, o, film);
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
