// `direct`: unscattered light plus single scattering, emission-free.
//
//   L = L_un + L_ssc                                   (Premoze et al. 2003, eqs. 15-17)
//   L_un  = L_bg(d_v) exp(-tau(x_in -> x_out))         eq. 15: background through the media
//   L_ssc = int T_v(s) sigma_s(x_s) sum_i P(-w_i, -d_v) E_i T_i(x_s) ds    eqs. 16-17
//           + the environment's single scattering, by multiple importance sampling of the
//             environment and the phase function (environment_lighting.h).
//
// Homogeneous media: per segment, stratified distance samples drawn from the mixture of the
// three channels' truncated exponentials (one-sample balance heuristic), unbiased.
// Other media: jittered ray marching over non-empty majorant segments; biased only through the
// trapezoidal view transmittance at the step size. T_i comes from the light cache (biased by
// its resolution) or from a shadow ray per sample. "auto" caches grid media only: a shadow
// ray through a homogeneous medium costs one boundary query and is exact, while the cache's
// trilinear depth cannot resolve skim milk's 0.05-0.14 mm mean free path at the terminator
// (measured: see docs/integrators.md, "Light cache").
//
// Parameters: docs/integrators.md (written from the declarations in the constructor).
#pragma once
#include <vector>

#include "integrators/interface/integrator.h"
#include "integrators/light_cache/light_transmittance.h"
#include "integrators/path/specular_chain.h"

namespace pivol {

class DirectIntegrator : public Integrator {
public:
    // For pi-wkb (environment_samples_parameter false): env_samples is not a parameter but 1, and
    // the caller says per segment how much of the environment's single scattering to add, as its
    // eq. 20 term carries all orders of the sky's light where it serves.
    explicit DirectIntegrator(Parameters& params, bool environment_samples_parameter = true);
    const LightTransmittance& lights() const { return m_lights; }
    std::string name() const override { return "direct"; }
    void prepare(const PrepareContext& context) override;
    RGB radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const override;
    // The same along one straight leg of a camera ray through dielectrics (specular_chain.h),
    // whose boundary crossings are already traced (pi-wkb and diffusion reuse them), with
    // environment_share[i] the part of the environment's single scattering added along segment
    // i of the path (empty: all of it everywhere).
    ViewLeg leg(const Ray& ray, const RayPath& path, SampleStream& stream, Scratch& scratch,
                const CacheLineVector<RGB>& environment_share = {}) const;

private:
    // Single scattering gathered along one medium segment, seen from the segment's start.
    RGB homogeneous_segment(const Ray& ray, const MediumSegment& seg, const RGB& env_share, SampleStream& stream,
                            Scratch& scratch) const;
    RGB marched_segment(const Ray& ray, const MediumSegment& seg, const RGB& env_share, SampleStream& stream,
                        Scratch& scratch) const;
    // Radiance scattered towards -ray.dir per unit sigma_s at x: lights and env_share of the
    // environment.
    RGB in_scattered(const Vec3& x, int region, const Ray& ray, const RGB& env_share, SampleStream& stream,
                     Scratch& scratch) const;
    RGB surface_radiance(const Ray& ray, const RayPath& path, SampleStream& stream, Scratch& scratch) const;

    LightTransmittance m_lights;
    int m_scatter_samples;
    double m_step;
    int m_env_samples;

    const Scene* m_scene = nullptr;
    const SceneAccel* m_accel = nullptr;
};

}  // namespace pivol
