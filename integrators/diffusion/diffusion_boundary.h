// The boundary a diffusing object sees: index-matched, or a smooth dielectric (the shape's
// `dielectric` material, interior index eta over the exterior's 1), through the Fresnel moments
// that diffusion theory needs (docs/physics.md section 7.3).
//
// With the moments C_i = integral_0^1 F(mu) mu^i dmu of the unpolarised Fresnel reflectance F
// met from inside (total internal reflection included), the P1 radiance's partial currents at
// the boundary give (d'Eon & Irving 2011, "A quantized-diffusion model for rendering translucent
// materials", their boundary condition from 2C1 and 3C2; d'Eon 2012, "A better dipole"; pbrt-v4's
// BeamDiffusionMS with FresnelMoment1/2):
//
//   exitance (the flux that crosses out):  M = (1 - 2 C1) phi / 4 + (1 - 3 C2) J_n / 2,
//   Robin condition (no diffuse light enters from outside):  phi + 2 A D n.grad phi = 0,
//                                                            A = (1 + 3 C2) / (1 - 2 C1),
//
// so at the boundary J_n = phi / (2A) and M = J_n. The moments are integrated numerically from
// the exact Fresnel equations (core/scene/dielectric.h), not taken from Egan & Hilgeman's fit
// F_dr = -1.440/eta^2 + 0.710/eta + 0.668 + 0.0636 eta used by Jensen et al. 2001 with
// A = (1 + F_dr)/(1 - F_dr): the exitance needs C1 and C2 themselves, and with both from one
// integral the Robin condition and the exitance agree (M = J_n exactly, so the grid solve
// conserves energy), with no fit error (the fit's is checked in the tests).
// Index-matched: every moment 0, A = 1, M = phi/4 + J_n/2, and every factor below exactly 1.
#pragma once
#include "core/scene/scene.h"

namespace pivol {

// integral_0^1 F(mu, eta) mu^i dmu, F = fresnel_dielectric (eta: the index beyond the boundary
// over the incident side's), by the midpoint rule.
double fresnel_moment(double eta, int i);

struct DiffusionBoundary {
    double eta = 1.0;           // interior index over exterior; 1: index-matched
    double c1 = 0.0, c2 = 0.0;  // Fresnel moments met from inside
    double c1_exterior = 0.0;   // C1 met from outside: normalises the exit lobe

    static DiffusionBoundary dielectric(double eta);
    bool index_matched() const { return eta == 1.0; }
    double A() const { return (1.0 + 3.0 * c2) / (1.0 - 2.0 * c1); }
    double fluence_weight() const { return 0.25 * (1.0 - 2.0 * c1); }  // of phi in M
    double flux_weight() const { return 0.5 * (1.0 - 3.0 * c2); }      // of J_n in M
    // 1 - F: the part of light at cosine mu outside (entering) that crosses; the same for the
    // refracted ray inside leaving (Fresnel is symmetric across a Snell pair).
    double transmittance(double mu_outside) const;
    // 1 - F of light inside at cosine mu to the normal (0 beyond the critical angle).
    double transmittance_from_inside(double mu_inside) const;
    // The cosine inside of the direction that refracts to cosine mu outside (Snell's law).
    double inside_cosine(double mu_outside) const;
    // The exit lobe times pi: (1 - F(mu_o)) / c, c = 1 - 2 C1(exterior), so that
    // (1 - F) / (c pi) integrates to 1 against cos over the hemisphere (pbrt-v4's
    // NormalizedFresnelBxDF and SeparableBSSRDF::Sw): diffuse exitance M leaves as radiance
    // M (1 - F) / (c pi).
    double exit_weight(double mu_outside) const { return transmittance(mu_outside) / diffuse_transmittance(); }
    // c = 1 - 2 C1(exterior): the part of a uniform sky's irradiance that enters.
    double diffuse_transmittance() const { return 1.0 - 2.0 * c1_exterior; }
};

// The boundary of a region's shape: its dielectric's, or index-matched (no shape, or ior 1).
DiffusionBoundary region_boundary(const Scene& scene, int region);

}  // namespace pivol
