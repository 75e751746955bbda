// The environment's light at a point, integrated against a normalised lobe of directions
// (core/base/direction_lobe.h: a phase function, an opaque surface's reflection) through
// whatever lies between:
// multiple importance sampling of the environment's own distribution (Environment::sample)
// and of the lobe, one sample each, balance heuristic (Veach 1997, eq. 9.11). Every integrator
// that lights a point by the environment goes through here; volpath uses the two halves apart,
// as its lobe sample is the path's next direction.
#pragma once
#include "accel/scene_transmittance.h"
#include "core/base/direction_lobe.h"
#include "core/media/phase.h"

namespace pivol {

// The phase function at a point seen along `ray_dir`: light arriving from `dir` scattered back
// towards the viewer, p(-dir, -ray_dir).
class PhaseLobe : public DirectionLobe {
public:
    PhaseLobe(const PhaseFunction& phase, const Vec3& ray_dir) : m_phase(phase), m_ray_dir(ray_dir) {}
    LobeSample sample(SampleStream& stream) const override;
    double pdf(const Vec3& dir) const override { return m_phase.eval(-dir, -m_ray_dir); }

private:
    const PhaseFunction& m_phase;
    Vec3 m_ray_dir;
};

// Estimate of int L_env(w) T(x, w) lobe(w) dw: both halves below.
RGB environment_through_lobe(const Scene& scene, const SceneAccel& accel, const Vec3& x, const DirectionLobe& lobe,
                             TransmittanceMethod method, SampleStream& stream, Scratch& scratch);

// The environment-sampling half: L T lobe / pdf_env, weighted against the lobe's own sampling.
RGB environment_sampled_half(const Scene& scene, const SceneAccel& accel, const Vec3& x, const DirectionLobe& lobe,
                             TransmittanceMethod method, SampleStream& stream, Scratch& scratch);

// The weight of the lobe-sampling half for a lobe-sampled direction `dir` (density lobe_pdf)
// along which the environment is reached.
inline double lobe_sampled_weight(const Scene& scene, const Vec3& dir, double lobe_pdf) {
    return balance_heuristic(lobe_pdf, scene.environment->pdf(dir));
}

}  // namespace pivol
