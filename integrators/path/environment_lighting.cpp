// Environment lighting by multiple importance sampling; see environment_lighting.h.
#include "integrators/path/environment_lighting.h"

#include "core/base/sampling.h"
#include "integrators/path/specular_chain.h"

namespace pivol {

LobeSample PhaseLobe::sample(SampleStream& stream) const {
    const PhaseSample ps = m_phase.sample(m_ray_dir, stream);  // value = pdf for every phase function
    return {ps.dir, ps.value};
}

RGB environment_sampled_half(const Scene& scene, const SceneAccel& accel, const Vec3& x, const DirectionLobe& lobe,
                             TransmittanceMethod method, SampleStream& stream, Scratch& scratch) {
    const EnvironmentSample s = scene.environment->sample(stream.next2());
    const double p = lobe.pdf(s.dir);
    // No shadow ray where the estimate is zero anyway (a black texel, or outside the lobe).
    if (!(s.pdf > 0.0) || !(p > 0.0) || s.radiance.is_black()) return RGB(0.0);
    const RGB T = scene_transmittance(scene, accel, Ray{x, s.dir}, k_infinity, method, stream, scratch);
    return s.radiance * T * (p * balance_heuristic(s.pdf, p) / s.pdf);
}

RGB environment_through_lobe(const Scene& scene, const SceneAccel& accel, const Vec3& x, const DirectionLobe& lobe,
                             TransmittanceMethod method, SampleStream& stream, Scratch& scratch) {
    RGB L = environment_sampled_half(scene, accel, x, lobe, method, stream, scratch);
    // The lobe-sampling half: lobe / pdf = 1. Through dielectric interfaces on the way it is the
    // only technique that reaches the environment (the half above is blocked there), so it
    // counts in full.
    const LobeSample s = lobe.sample(stream);
    if (!(s.pdf > 0.0)) return L;
    // A black direction of the map needs no ray, unless an interface could turn it.
    if (scene.environment->radiance(s.dir).is_black() && scene.first_dielectric_shape() < 0) return L;
    const EnvironmentPath e = follow_to_environment(scene, accel, Ray{x, s.dir}, method, stream, scratch);
    if (e.throughput.is_black()) return L;
    const double mis = e.crossed_interface ? 1.0 : lobe_sampled_weight(scene, s.dir, s.pdf);
    return L + scene.environment->radiance(e.dir) * e.throughput * mis;
}

}  // namespace pivol
