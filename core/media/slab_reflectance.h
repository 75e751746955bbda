// Exact total reflectance of a semi-infinite, index-matched (n = 1 on both sides), homogeneous
// medium with Henyey-Greenstein scattering, and its inverse in the single-scattering albedo.
//
// Why: users describe a translucent material by the diffuse reflectance they see and a mean free
// path; pivol has to turn that into an albedo that its own unbiased transport reproduces.
// Diffusion fits (photon beam diffusion tables, Christensen-Burley) are not exact enough at
// moderate albedo and g, so the forward map here is the 1-D transport answer itself, by the
// adding-doubling method (Prahl 1995, "The adding-doubling method", in Welch & van Gemert (eds.),
// Optical-Thermal Response of Laser-Irradiated Tissue, ch. 5; van de Hulst 1980, Multiple Light
// Scattering, vol. 1). Method and conventions: slab_reflectance.cpp.
#pragma once
#include <vector>

namespace pivol {

// Both totals of one half-space: Prahl's UR1 (collimated normal incidence) and URU (diffuse,
// Lambertian incidence), each the hemispherical reflectance of all orders of scattering.
struct SemiInfiniteReflectance {
    double normal;   // UR1
    double diffuse;  // URU
};

// Gauss-Legendre points per hemisphere used by the functions below.
inline constexpr int k_slab_quadrature_points = 32;

// albedo in [0, 1], g in (-1, 1), quadrature_points in [2, 256]; throws std::invalid_argument
// otherwise. Exposed with the point count so that tests can check convergence by doubling it.
SemiInfiniteReflectance semi_infinite_reflectance(double albedo, double g,
                                                  int quadrature_points = k_slab_quadrature_points);

// URU: total hemispherical reflectance under uniform (Lambertian) incidence. Increasing in albedo,
// 0 at albedo 0 and 1 at albedo 1 (a conservative half-space returns all light).
double semi_infinite_diffuse_reflectance(double albedo, double g);

// UR1: total hemispherical reflectance under collimated normal incidence.
double semi_infinite_normal_reflectance(double albedo, double g);

// The albedo whose semi_infinite_diffuse_reflectance(albedo, g) is `reflectance`, to about 1e-10
// in albedo. reflectance must lie in [0, 1) (throws std::invalid_argument otherwise, and for g
// outside (-1, 1)); a reflectance so close to 1 that the computed R(1, g), whose thickness is
// capped, is not above it gives albedo 1.
double albedo_for_diffuse_reflectance(double reflectance, double g);

// albedo_for_diffuse_reflectance for many reflectances of one g (a texture's texels): the forward
// map tabulated once on 129 points of x = sqrt(1 - albedo), in which it is smooth, and inverted
// by linear interpolation in x (within 1e-4 in albedo of the exact inverse: tests).
class DiffuseReflectanceInverse {
public:
    explicit DiffuseReflectanceInverse(double g);  // throws std::invalid_argument for g outside (-1, 1)
    // The albedo for a reflectance in [0, 1) (throws otherwise); 1 above the table's R(1, g).
    double albedo(double reflectance) const;

private:
    std::vector<double> m_reflectance;  // at x_i = i / (size - 1): decreasing from R(1, g) to 0
};

}  // namespace pivol
