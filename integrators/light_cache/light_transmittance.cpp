// Cached or exact transmittance towards delta lights.
#include "integrators/light_cache/light_transmittance.h"

#include "core/base/error.h"

namespace pivol {

namespace {
LightTransmittance::CacheMode read_cache_mode(Parameters& p) {
    using Mode = LightTransmittance::CacheMode;
    Mode mode = Mode::automatic;
    p.custom({"light_cache", "true, false, or one of auto, on, off", "auto",
              "transmittance towards delta lights from the light cache; auto caches non-uniform (grid) media only"},
             [&](JsonReader& r) {
                 if (r.has("light_cache") && r.json()["light_cache"].is_boolean())
                     mode = r.boolean("light_cache", true) ? Mode::on : Mode::off;
                 else {
                     const std::string s = r.choice("light_cache", {"auto", "on", "off"}, std::string("auto"));
                     mode = s == "on" ? Mode::on : s == "off" ? Mode::off : Mode::automatic;
                 }
                 return std::string(mode == Mode::on ? "on" : mode == Mode::off ? "off" : "auto");
             });
    return mode;
}
}  // namespace

LightTransmittance::LightTransmittance(Parameters& p)
    : m_mode(read_cache_mode(p)),
      m_resolution(
          p.integer("light_cache_resolution", 0, 0, 1024,
                    "cache nodes along the region's longest axis; 0: the grid's voxel count capped at 64, or 64")),
      m_shadow_method(p.choice("transmittance", {"quadrature", "ratio_tracking"}, "ratio_tracking",
                               "estimator for shadow rays the cache does not serve (environment directions, or all "
                               "with the cache off): ratio tracking is unbiased and costs about the majorant optical "
                               "depth; quadrature is deterministic (exact optical depth) and costs about the voxels "
                               "crossed") == "ratio_tracking"
                          ? TransmittanceMethod::ratio_tracking
                          : TransmittanceMethod::quadrature) {}

void LightTransmittance::prepare(const PrepareContext& context) {
    const auto& [scene, accel, log] = context;
    m_scene = &scene;
    m_accel = &accel;
    m_caches.reset();
    m_manifold.reset();
    if (const int shape = scene.first_dielectric_shape(); shape >= 0) {
        if (m_mode == CacheMode::on)
            throw InputError(scene.file, "/integrator/light_cache",
                             "on: a light cache holds straight optical depths, which cannot cross the dielectric "
                             "boundary of shape " +
                                 scene.shape_label(shape) + "; use auto or off");
        m_manifold.emplace(scene, accel, m_shadow_method);
        log.add("light cache", "none: manifold NEE through the dielectric boundaries instead", 0.0, 0);
        return;
    }
    if (m_mode == CacheMode::off || scene.lights.empty()) return;
    std::vector<bool> wanted(scene.regions.size());
    for (size_t r = 0; r < wanted.size(); ++r)
        wanted[r] = m_mode == CacheMode::on || !scene.media[scene.regions[r].medium].uniform();
    m_caches = std::make_unique<LightCaches>(scene, accel, m_resolution, wanted);
    if (m_caches->count() == 0) return;
    const glm::ivec3 r = m_caches->first_resolution();
    log.add("light cache",
            std::to_string(m_caches->count()) + " grid(s), first " + std::to_string(r.x) + "x" + std::to_string(r.y) +
                "x" + std::to_string(r.z),
            m_caches->build_seconds(), m_caches->memory_bytes());
}

LightArrival LightTransmittance::arrival(int light, const Vec3& x, int region, SampleStream& stream,
                                         Scratch& scratch) const {
    if (m_manifold) return m_manifold->arrival(x, *m_scene->lights[light], stream, scratch);
    LightArrival a = m_scene->lights[light]->arrival(x);
    if (!a.irradiance.is_black()) a.irradiance *= towards(light, a, x, region, stream, scratch);
    return a;
}

RGB LightTransmittance::towards(int light, const LightArrival& a, const Vec3& x, int region, SampleStream& stream,
                                Scratch& scratch) const {
    if (m_manifold) {
        const RGB through = m_manifold->arrival(x, *m_scene->lights[light], stream, scratch).irradiance;
        RGB factor;
        for (int c = 0; c < 3; ++c) factor[c] = a.irradiance[c] > 0.0 ? through[c] / a.irradiance[c] : 0.0;
        return factor;
    }
    if (m_caches)
        if (const LightCache* c = m_caches->get(light, region)) return c->transmittance(x);
    return scene_transmittance(*m_scene, *m_accel, Ray{x, a.to_light}, a.distance, m_shadow_method, stream, scratch);
}

RGB surface_delta_lighting(const Scene& scene, const SceneAccel& accel, const Vec3& p, const DirectionLobe& lobe,
                           TransmittanceMethod method, SampleStream& stream, Scratch& scratch) {
    RGB L;
    for (const auto& light : scene.lights) {
        const LightArrival a = light->arrival(p);
        const double density = lobe.pdf(a.to_light);
        if (!(density > 0.0) || a.irradiance.is_black()) continue;
        L += a.irradiance * density *
             scene_transmittance(scene, accel, Ray{p, a.to_light}, a.distance, method, stream, scratch);
    }
    return L;
}

RGB LightTransmittance::delta_inscatter(const Vec3& x, int region, const Vec3& w_out, SampleStream& stream,
                                        Scratch& scratch) const {
    const PhaseFunction& phase = m_scene->media[m_scene->regions[region].medium].phase();
    RGB L;
    for (size_t l = 0; l < m_scene->lights.size(); ++l) {
        const LightArrival a = arrival(int(l), x, region, stream, scratch);
        if (!a.irradiance.is_black()) L += a.irradiance * phase.eval(-a.to_light, w_out);
    }
    return L;
}

}  // namespace pivol
