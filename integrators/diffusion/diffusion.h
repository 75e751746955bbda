// `diffusion`: translucent objects by a diffusion BSSRDF (docs/physics.md section 7).
//
//   L = L_un + L_ssc + T_v L_msc(x_o)
//   L_un, L_ssc: exactly the `direct` integrator (eqs. 15-17 of Premoze et al. 2003);
//   L_msc(x_o) = (1/pi) integral over the object's surface of R(|x_o - x_i|) E(x_i) dA(x_i):
//                the multiply scattered light leaving the surface point x_o where the view
//                ray enters a homogeneous medium, from the irradiance E at every surface point
//                x_i, with R the photon beam diffusion profile (diffusion_profile.h) and T_v the
//                view transmittance up to x_o. Index-matched boundaries: exitance leaves as
//                Lambertian radiance M / pi.
//
// The surface integral is estimated with probe rays, as pbrt-v4's BSSRDF sampling (Christensen
// and King's method; King, Kulla, Conty, Fajardo 2013, "BSSRDF Importance Sampling"): a radius r
// from one channel's profile, an axis (the normal with probability 1/2, each tangent 1/4), a
// probe of half-length sqrt(r_max^2 - r^2) along the axis through the point at distance r,
// one of its crossings with the object's surface chosen uniformly; the density of that point
// sums all three axes and channels (one-sample MIS). E(x_i) is the delta lights' irradiance
// through shadow rays (whatever lies between, the object itself included) plus the environment's,
// by one cosine-sampled direction. Media that are not uniform, or have no boundary shape, get
// `direct`'s answer alone (their multiple scattering is `pi-wkb`'s business).
//
// Parameters (all of `direct`'s, then probe_samples): docs/integrators.md.
#pragma once
#include <memory>
#include <vector>

#include "integrators/diffusion/diffusion_profile.h"
#include "integrators/direct.h"

namespace pivol {

class DiffusionIntegrator : public Integrator {
public:
    explicit DiffusionIntegrator(Parameters& params);
    std::string name() const override { return "diffusion"; }
    void prepare(const PrepareContext& context) override;
    RGB radiance(const Ray& ray, SampleStream& stream) const override;

private:
    RGB multiple_scattering(const Vec3& x_o, const Vec3& n_o, int region, SampleStream& stream) const;
    RGB irradiance(const Vec3& x, const Vec3& n, SampleStream& stream) const;

    DirectIntegrator m_direct;
    int m_probe_samples;
    const Scene* m_scene = nullptr;
    const SceneAccel* m_accel = nullptr;
    std::vector<std::unique_ptr<DiffusionProfile>> m_profiles;  // per medium; null: not diffused
};

}  // namespace pivol
