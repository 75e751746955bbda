// Scene loading, preparation and rendering for the subcommands.
#include "apps/render_session.h"

#include <chrono>

#include "accel/first_hit_features.h"
#include "core/base/parallel.h"
#include "core/scene/scene_loader.h"

namespace pivol {

namespace {

void record_scene_parts(const Scene& scene, const SceneAccel& accel, BuildLog& log) {
    if (accel.has_bvh())
        log.add("BVH",
                "Embree, " + std::to_string(scene.shapes.size()) + " shape(s), " +
                    std::to_string(accel.triangle_count()) + " triangles",
                accel.build_seconds(), accel.triangle_count() * 48);
    for (const Medium& m : scene.media) m.density().record_build(log);
}

}  // namespace

RenderSession::RenderSession(const std::string& scene_path, const std::vector<std::string>& overrides,
                             const std::string& integrator)
    : RenderSession(load_scene(scene_path, overrides, integrator)) {}

RenderSession::RenderSession(Scene scene)
    : m_scene(std::move(scene)), m_integrator(create_integrator(m_scene.integrator, m_scene.file)) {}

RenderSession::~RenderSession() = default;

void RenderSession::prepare() {
    const auto start = std::chrono::steady_clock::now();
    m_accel = std::make_unique<SceneAccel>(m_scene);
    record_scene_parts(m_scene, *m_accel, m_log);
    m_integrator->prepare({m_scene, *m_accel, m_log});
    m_prepare_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

ImageMetadata RenderSession::image_metadata(const RenderResult& r, uint64_t seed, double earlier_seconds) const {
    std::string overrides;
    for (const std::string& o : m_scene.overrides) overrides += (overrides.empty() ? "" : "\n") + o;
    ImageMetadata metadata = {{"pivol:version", std::string(PIVOL_VERSION)},
                              {"pivol:integrator", m_integrator->name()},
                              {"pivol:parameters", m_integrator->parameter_summary()},
                              {"pivol:scene", m_scene.file},
                              {"pivol:sceneHash", m_scene.content_hash},
                              {"pivol:sceneOnlyHash", m_scene.scene_only_hash},
                              {"pivol:overrides", overrides},
                              {"pivol:resolvedScene", m_scene.resolved_json},
                              {"pivol:units", m_scene.units},
                              {"pivol:seed", int(seed)},
                              {"pivol:threads", r.threads},
                              {"samplesPerPixel", r.spp},
                              {"pivol:passes", r.passes},
                              {"renderTimeSeconds", float(earlier_seconds + r.seconds)}};
    if (m_scene.film.noise_threshold > 0.0) {  // adaptive sampling: samplesPerPixel is the least any pixel took
        metadata["pivol:noiseThreshold"] = float(m_scene.film.noise_threshold);
        metadata["pivol:maxSamplesPerPixel"] = r.max_spp;
        metadata["pivol:meanSamplesPerPixel"] = float(r.mean_spp);
    }
    return metadata;
}

RadianceFn RenderSession::radiance() const {
    return
        [this](const Ray& ray, SampleStream& s, Scratch& scratch) { return m_integrator->radiance(ray, s, scratch); };
}

RenderOptions RenderSession::with_features(RenderOptions options, const Film& film) const {
    if (film.has_features())
        options.features = [this](const Ray& ray, Scratch& scratch) {
            return first_hit_features(m_scene, *m_accel, ray, scratch);
        };
    return options;
}

RenderResult RenderSession::render(const RenderOptions& options, Film& film, const PassCallback& after_pass) const {
    const Camera camera(m_scene.camera, film.width(), film.height());
    return render_image(camera, radiance(), with_features(options, film), film, after_pass);
}

void RenderSession::render_tiles(const RenderOptions& options, Film& film, int first_tile, int end_tile,
                                 uint32_t target) const {
    const Camera camera(m_scene.camera, film.width(), film.height());
    const RadianceFn L = radiance();
    const RenderOptions o = with_features(options, film);
    parallel_for_index(first_tile, end_tile, [&](int tile) { render_tile(camera, L, o, film, tile, target); });
}

}  // namespace pivol
