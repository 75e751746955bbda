// The similarity tail; see similarity_tail.h for the estimator.
#include "integrators/walk/similarity_tail.h"

#include <chrono>

#include "core/media/delta_eddington.h"

namespace pivol {

SimilarityTail::SimilarityTail(Parameters& p)
    : m_orders(p.integer("similarity_orders", 2, 0, 1000000,
                         "exact scattering vertices inside a forward-scattering object before the walk "
                         "scatters once more and goes on in the object's delta-Eddington medium; larger is "
                         "closer to volpath and noisier")),
      m_depth_in_paths(p.number("similarity_depth", 1.0, 0.0, 1e6,
                                "how deep inside its object (in transport mean free paths of its most penetrating "
                                "channel) a walk must be to go on in the reduced medium")) {}

namespace {
// What a copy of the scene holds beyond the media: its meshes.
size_t mesh_bytes(const Scene& scene) {
    size_t bytes = 0;
    for (const Shape& s : scene.shapes) bytes += s.mesh.memory_bytes();
    return bytes;
}
}  // namespace

void SimilarityTail::prepare(const PrepareContext& context, const VolumeWalk& walk) {
    const auto start = std::chrono::steady_clock::now();
    m_scene = &context.scene;
    m_walk = &walk;
    std::vector<Medium> media = context.scene.media;
    m_handover_depth.assign(context.scene.regions.size(), -1.0);
    int served = 0;
    for (size_t r = 0; r < context.scene.regions.size(); ++r) {
        const MediumRegion& region = context.scene.regions[r];
        const Medium& medium = context.scene.media[region.medium];
        // Textured media keep their walks: a tail's walk would not know the albedo they entered by.
        if (region.shape < 0 || !medium.uniform() || medium.textured() || !medium.scatters()) continue;
        if (const std::optional<Medium> reduced = delta_eddington(medium)) {
            media[region.medium] = *reduced;
            m_handover_depth[r] = m_depth_in_paths * medium.longest_transport_mean_free_path();
            ++served;
        }
    }
    m_reduced_walk.reset();
    m_reduced_scene.reset();
    if (served > 0) {  // a scene with nothing to reduce pays for no copy
        m_reduced_scene = std::make_unique<Scene>(context.scene);
        m_reduced_scene->media = std::move(media);
        m_reduced_walk.emplace(walk);
        m_reduced_walk->prepare(PrepareContext{*m_reduced_scene, context.accel, context.log});
    }
    context.log.add("similarity",
                    std::to_string(served) + " region(s) go on in their delta-Eddington medium after " +
                        std::to_string(m_orders) + " scattering vertices" +
                        (served > 0 ? " (a copy of the scene)" : ""),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                    m_reduced_scene ? sizeof(Scene) + mesh_bytes(*m_reduced_scene) : 0);
}

RGB SimilarityTail::in_scattered(const Vec3& x, const Vec3& w_out, int region, SampleStream& stream, Scratch& scratch,
                                 FunctionRef<double(int light)> unscattered_weight) const {
    const Medium& medium = m_scene->media[m_scene->regions[region].medium];
    // E T* in full, less the share (1 - w) of E T that the last vertex's light segments took.
    // The two shadow rays cross the same media, the served ones thinner in the reduced scene, so
    // the difference is not negative where the rest is homogeneous; a ratio-tracked grid on the
    // way could make it so in one sample, which is clamped.
    const RGB reduced =
        m_reduced_walk->delta_lights_through(x, w_out, medium, stream, scratch, [](size_t) { return 1.0; });
    const RGB taken = m_walk->delta_lights_through(x, w_out, medium, stream, scratch,
                                                   [&](size_t j) { return 1.0 - unscattered_weight(int(j)); });
    const RGB at_x =
        max(reduced - taken, RGB(0.0)) + m_reduced_walk->environment_through(x, w_out, medium, stream, scratch);
    // The walk's own convention: the phase function is sampled around the direction of travel.
    const PhaseSample next = medium.phase().sample(-w_out, stream);
    return at_x + m_reduced_walk->radiance(Ray{x, next.dir}, stream, scratch, nullptr, next.value);
}

}  // namespace pivol
