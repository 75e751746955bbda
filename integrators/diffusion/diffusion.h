// `diffusion`: translucent objects by a diffusion BSSRDF (docs/physics.md section 7).
//
//   L = L_un + L_ssc + T_v L_msc(x_o)
//   L_un, L_ssc: exactly the `direct` integrator (eqs. 15-17 of Premoze et al. 2003);
//   L_msc(x_o):  the diffusion BSSRDF's multiple scattering leaving the surface point x_o where
//                the view ray enters a homogeneous medium (diffusion_bssrdf.h), with T_v the
//                view transmittance up to x_o.
// Media that are not uniform, or have no boundary shape, get `direct`'s answer alone (their
// multiple scattering is `pi-wkb`'s business).
//
// Parameters (all of `direct`'s, then probe_samples): docs/integrators.md.
#pragma once
#include "integrators/diffusion/diffusion_bssrdf.h"
#include "integrators/direct/direct.h"

namespace pivol {

class DiffusionIntegrator : public Integrator {
public:
    explicit DiffusionIntegrator(Parameters& params);
    std::string name() const override { return "diffusion"; }
    void prepare(const PrepareContext& context) override;
    RGB radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const override;

private:
    DirectIntegrator m_direct;
    DiffusionBssrdf m_bssrdf;
    const Scene* m_scene = nullptr;
    const SceneAccel* m_accel = nullptr;
};

}  // namespace pivol
