// Zero-variance-based guiding of a walk towards the nearest surface (Dwivedi sampling):
// Krivanek and d'Eon 2014, "A zero-variance-based sampling scheme for Monte Carlo subsurface
// scattering"; Meng, Hanika and Dachsbacher 2016, "Improving the Dwivedi sampling scheme" (the
// direction to the closest surface point; one-sample MIS with classical sampling).
//
// Deep in a homogeneous half-space the adjoint (importance) of a photon decays as
// exp(-kappa z) with depth z, kappa = sigma_t / nu_0, nu_0 > 1 the discrete eigenvalue of the
// transport equation (for isotropic scattering of albedo a, a nu_0 / 2 ln((nu_0 + 1)/(nu_0 - 1))
// = 1; Case and Zweifel 1967). Sampling the next free path and direction in proportion to the
// kernel times that importance makes every path's weight nearly constant: free paths with the
// extinction sigma_t (1 - mu / nu_0), mu the cosine towards the surface, and directions weighted
// by the importance's angular part (Krivanek and d'Eon 2014).
//
// Anisotropic media (docs/physics.md 3.2): kappa is the similarity-reduced problem's (transport
// coefficient sigma_t' = sigma_t (1 - a g), reduced albedo a (1 - g)/(1 - a g)); the direction
// density is the phase function times the importance's first angular moment, p(w_in . w)
// (1 + b mu) / (1 + b g mu_in), exact to normalise for any phase function of mean cosine g
// (its mean direction is g w_in), with b = kappa / (sigma_t (1 - g)) from the transport
// equation's balance to first order in mu; isotropic media get b = 1 / nu_0, the first-order
// form of Dwivedi's 1 / (nu_0 - mu).
//
// One guide for all channels, that of the channel of highest albedo, which steers least (as
// Blender Cycles' random walk does): a guide per hero channel sends the low-albedo channels'
// walks to the surface so hard that the high-albedo channel, whose light comes from deep, is
// left undersampled (measured: BENCHMARKS.md, "Zero-variance walks").
#pragma once
#include "core/base/color.h"
#include "core/base/math.h"
#include "core/media/medium.h"

namespace pivol {

class SampleStream;

// 1 / nu_0 for isotropic scattering of single-scattering albedo `albedo`: the x in (0, 1) with
// atanh(x) / x = 1 / albedo; 0 for albedo 1 (no decay: the guide is off).
double dwivedi_inverse_eigenvalue(double albedo);

class ZeroVarianceGuide {
public:
    // For a homogeneous medium of these coefficients and phase function.
    ZeroVarianceGuide(const Coefficients& coefficients, const PhaseFunction& phase);
    // Whether the guide steers too little to pay (albedo near 1: nu_0 large).
    bool inert() const;

    // A direction from the phase function around w_in, tilted towards the unit `to_surface`
    // (rejection sampling from the phase function).
    Vec3 sample_direction(const Vec3& w_in, const Vec3& to_surface, SampleStream& stream) const;
    // The tilted direction density of w over the phase function's.
    double direction_ratio(const Vec3& w_in, const Vec3& w, const Vec3& to_surface) const;
    // Per channel, the extinction that guided free paths along w are sampled with.
    RGB stretched_sigma_t(const Vec3& w, const Vec3& to_surface) const;

    double tilt() const { return m_tilt; }
    double stretch() const { return m_stretch; }

private:
    PhaseFunction m_phase;
    RGB m_sigma_t;
    double m_g;
    double m_stretch;  // kappa / sigma_t: guided free paths see the extinction sigma_t (1 - stretch mu)
    double m_tilt;     // b
};

}  // namespace pivol
