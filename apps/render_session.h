// A scene loaded and made ready to render: the steps `pivol render` and `pivol compare` share.
// Loading (which checks the scene) and preparing (BVH, grids' majorants, light caches,
// integrator tables: the expensive part) are separate, so a command can check its outputs in
// between and fail before any work.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/image/image_io.h"
#include "core/render/render_loop.h"
#include "integrators/interface/integrator.h"

namespace pivol {

class RenderSession {
public:
    // Throws InputError for a bad scene or integrator parameter.
    RenderSession(const std::string& scene_path, const std::vector<std::string>& overrides,
                  const std::string& integrator);
    explicit RenderSession(Scene scene);           // a scene loaded already (compare, tests)
    RenderSession(const RenderSession&) = delete;  // the accelerator refers to the scene
    ~RenderSession();

    void prepare();  // builds what the scene needs, recording each part in log()
    // A film made with feature buffers gets them (accel/first_hit_features.h).
    RenderResult render(const RenderOptions& options, Film& film, const PassCallback& after_pass = {}) const;
    // The tiles [first_tile, end_tile) of `film` to `target` samples on this process's threads:
    // a unit of work handed out by another process (apps/mpi).
    void render_tiles(const RenderOptions& options, Film& film, int first_tile, int end_tile, uint32_t target) const;

    // The header of every image rendered from this session (render's outputs, snapshots and
    // partial files, compare's references and budget images): enough to reproduce it, with the
    // overrides and the resolved scene. `seed` is the one the render used; `earlier_seconds`
    // the render time of a resumed partial image.
    ImageMetadata image_metadata(const RenderResult& result, uint64_t seed, double earlier_seconds = 0.0) const;

    const Scene& scene() const { return m_scene; }
    const Integrator& integrator() const { return *m_integrator; }
    const SceneAccel& accel() const { return *m_accel; }  // after prepare()
    const BuildLog& log() const { return m_log; }
    double prepare_seconds() const { return m_prepare_seconds; }

private:
    RadianceFn radiance() const;
    // `options`, with the features of the first hits for a film that keeps feature buffers.
    RenderOptions with_features(RenderOptions options, const Film& film) const;

    Scene m_scene;
    std::unique_ptr<Integrator> m_integrator;
    std::unique_ptr<SceneAccel> m_accel;
    BuildLog m_log;
    double m_prepare_seconds = 0.0;
};

}  // namespace pivol
