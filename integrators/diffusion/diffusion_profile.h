// Radial diffusion profiles of a homogeneous medium behind an index-matched boundary: R(r), the
// multiply scattered radiant exitance at distance r from where unit power enters a semi-infinite
// half-space (docs/physics.md section 5). Two models:
//
// - beam: photon beam diffusion (Habel, Christensen, Jarosz 2013, "Photon Beam Diffusion",
//   eqs. 9-11): the entering beam's first scattering at depth z (density sigma'_t e^{-sigma'_t z})
//   starts a dipole; the dipoles are summed over z by 100-point quadrature, with Grosjean's
//   diffusion coefficient D = (2 sigma_a + sigma'_s) / (3 sigma'_t^2) and the exitance of
//   fluence and flux (the "better dipole", d'Eon 2012). Orders >= 2 only: single scattering is
//   computed exactly along the view ray by `direct`.
// - dipole: the classical dipole of Jensen, Marschner, Levoy, Hanrahan 2001 (eq. 4), a single
//   point source at depth 1/sigma'_t, which includes single scattering in its total.
//
// Index-matched boundary (A = 1): the Fresnel moments vanish, the extrapolation distance is 2D
// and the exitance is phi/4 + E_n/2 (pbrt-v4 and Habel et al. with eta = 1).
//
// Each channel's profile is tabulated once on a geometric radius grid, with the cumulative
// distribution of 2 pi r R(r) for importance sampling the radius of a surface probe.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/media/medium.h"

namespace pivol {

enum class DiffusionModel { beam, dipole };

// R(r) of one channel (per unit area and unit entering power), untabulated.
double beam_diffusion_exitance(double sigma_a, double sigma_s, double g, double r);
double classical_dipole_exitance(double sigma_a, double sigma_s, double g, double r);
// Jensen et al. 2001's closed form of the dipole's total diffuse reflectance,
// integral of R(r) 2 pi r dr, for reduced albedo alpha' = sigma'_s / sigma'_t and A = 1.
double classical_dipole_total_reflectance(double reduced_albedo);

class DiffusionProfile {
public:
    DiffusionProfile(const Coefficients& sigma, double g, DiffusionModel model);

    RGB exitance(double r) const;                       // R(r) per channel, tabulated
    RGB total_reflectance() const { return m_total; }   // integral of R(r) 2 pi r dr to r_max
    double sample_radius(int channel, double u) const;  // r with density pdf_radius
    double pdf_radius(int channel, double r) const;     // density of r in [0, r_max]: 2 pi r R / total
    double max_radius(int channel) const { return m_radii[channel].back(); }
    size_t memory_bytes() const;

private:
    std::array<std::vector<double>, 3> m_radii, m_values, m_cdf;
    RGB m_total;
};

}  // namespace pivol
