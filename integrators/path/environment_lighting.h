// The environment's light at a point, integrated against a normalised lobe of directions (a
// phase function, or a Lambertian surface's cosine lobe) through whatever lies between:
// multiple importance sampling of the environment's own distribution (Environment::sample)
// and of the lobe, one sample each, balance heuristic (Veach 1997, eq. 9.11). Every integrator
// that lights a point by the environment goes through here; volpath uses the two halves apart,
// as its lobe sample is the path's next direction.
#pragma once
#include "accel/scene_transmittance.h"
#include "core/base/sampling.h"
#include "core/media/phase.h"

namespace pivol {

struct LobeSample {
    Vec3 dir;  // looking away from the point, towards the environment
    double pdf;
};

// A normalised density of looking directions that can be sampled exactly.
class DirectionLobe {
public:
    virtual ~DirectionLobe() = default;
    virtual LobeSample sample(SampleStream& stream) const = 0;
    virtual double pdf(const Vec3& dir) const = 0;
};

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

// cos(theta) / pi about the unit normal n (zero below the surface).
class CosineLobe : public DirectionLobe {
public:
    explicit CosineLobe(const Vec3& n) : m_n(n) {}
    LobeSample sample(SampleStream& stream) const override;
    double pdf(const Vec3& dir) const override { return std::max(0.0, glm::dot(m_n, dir)) * k_inv_pi; }

private:
    Vec3 m_n;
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
