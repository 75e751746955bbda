// The radial profile of multiple scattering in a homogeneous medium behind an index-matched or
// smooth dielectric boundary: R(r), the radiant exitance at distance r from where unit power
// enters a semi-infinite half-space, by photon beam diffusion (Habel, Christensen, Jarosz 2013, "Photon
// Beam Diffusion: A Hybrid Monte Carlo Method for Subsurface Scattering", Sec. 4; pbrt-v4's
// BeamDiffusionMS follows it). The entering beam first scatters at depth z with density
// sigma'_t e^{-sigma'_t z}; each such event starts a dipole (a real source at z, a mirrored
// negative one above the extrapolated boundary), and the dipoles are summed over z by quadrature.
// Grosjean's diffusion coefficient D = (2 sigma_a + sigma'_s) / (3 sigma'_t^2) and the exitance
// phi/4 + E_n/2 of fluence and flux (d'Eon 2012, "A better dipole") replace the classical ones.
// Orders >= 2 only: the integrator computes single scattering exactly along the view ray.
//
// The boundary (diffusion_boundary.h) sets the extrapolation distance 2AD (the virtual source
// at z + 4AD) and the exitance's weights (1 - 2C1)/4 of phi and (1 - 3C2)/2 of E_n, as in
// pbrt-v4's BeamDiffusionMS; index-matched: 2D, phi/4 + E_n/2 (docs/physics.md section 7.3).
// R(r) is the power that crosses the boundary outwards per unit power that has entered.
//
// Each channel's profile is tabulated once on a geometric grid of radii, with the cumulative
// distribution of 2 pi r R(r) for importance sampling the radius of a surface probe.
//
// Energy: diffusion overestimates the semi-infinite medium's multiple scattering by up to a
// quarter at high albedo (docs/physics.md section 7), which at albedo 1 would send out more light
// than enters. The table is therefore capped so that its total never exceeds 1 - R_ss, all the
// light that single scattering (computed exactly, for the medium's own phase function) does not
// already send back from the half-space at normal incidence.
#pragma once
#include <array>
#include <vector>

#include "core/media/medium.h"
#include "integrators/diffusion/diffusion_boundary.h"

namespace pivol {

// Fluence phi and outgoing flux E_n at the surface, distance r from the axis of a dipole whose
// real source (unit power) is at depth z_real and whose negative image is at height z_virtual
// above the surface (Jensen et al. 2001, eq. 4 and the fluence before it).
struct DipoleSurfaceField {
    double fluence, flux;
};
DipoleSurfaceField dipole_surface_field(double r, double z_real, double z_virtual, double D, double sigma_tr);

// Grosjean's diffusion coefficient D = (2 sigma_a + sigma'_s) / (3 sigma'_t^2), which both
// diffusion models use instead of the classical 1 / (3 sigma'_t).
double grosjean_coefficient(double sigma_a, double sigma_s_reduced);

// R(r) of one channel by photon beam diffusion, per unit area and unit entering power.
double beam_diffusion_exitance(double sigma_a, double sigma_s, double g, double r,
                               const DiffusionBoundary& boundary = {});

// The classical dipole (Jensen et al. 2001, eq. 4, the image source at z_r + 4AD):
// R_d(r) = alpha' E_n with the source at z_r = 1/sigma'_t and D = 1 / (3 sigma'_t), and its
// closed-form total (the paper's total diffuse reflectance, its BRDF approximation in Sec. 2.4;
// the equation's number not checked against the paper), integral of R_d(r) 2 pi r dr =
// (alpha'/2)(1 + e^{-(4/3) A sqrt(3(1 - alpha'))}) e^{-sqrt(3(1 - alpha'))}. The two check the
// dipole's flux against each other (tests); pivol renders with the beam profile.
double classical_dipole_exitance(double sigma_a, double sigma_s, double g, double r, double A = 1.0);
double classical_dipole_total_reflectance(double reduced_albedo, double A = 1.0);

// Single scattering's total reflectance of a semi-infinite medium of this albedo and phase
// function at normal incidence: the integral over the hemisphere of a P mu / (1 + mu) (the
// closed-form slab of docs/physics.md 4.5 with tau -> infinity), times the boundary's
// transmittance 1 - F(mu) on the way out; per unit power entering.
double single_scattering_reflectance(double albedo, const PhaseFunction& phase, const DiffusionBoundary& boundary = {});
// The same under uniform (diffuse) incidence: the integral over incoming cosines mu0 (weighted
// 2 mu0, and 1 - F(mu0) / c behind a dielectric, refracted to mu0' inside) and outgoing
// directions of a P mu / (mu + mu0') (1 - F(mu)). Larger than at normal incidence, as light
// entering obliquely scatters nearer the surface.
double diffuse_single_scattering_reflectance(double albedo, const PhaseFunction& phase,
                                             const DiffusionBoundary& boundary = {});

class DiffusionProfile {
public:
    DiffusionProfile(const Coefficients& sigma, const PhaseFunction& phase, const DiffusionBoundary& boundary = {});

    RGB exitance(double r) const;                      // R(r) per channel, interpolated in the table
    RGB total_reflectance() const { return m_total; }  // integral of R(r) 2 pi r dr up to max_radius
    // A radius with density pdf_radius(channel, r), for u in [0, 1).
    double sample_radius(int channel, double u) const;
    // The density of sample_radius's r: 2 pi r R(r) / total, piecewise constant per table cell.
    double pdf_radius(int channel, double r) const;
    double max_radius(int channel) const { return m_radii[channel].back(); }
    size_t memory_bytes() const;

private:
    // Per channel: radii r_0 = 0 < r_1 < ..., R at each, and the cumulative mass of 2 pi r R
    // (trapezoids), normalised to 1 at the last radius.
    std::array<std::vector<double>, 3> m_radii, m_values, m_cdf;
    RGB m_total;
};

}  // namespace pivol
