// The multiply-scattered phase function P_MS(theta; l) of Premoze, Ashikhmin & Shirley 2003,
// eq. 12, for a path of scattering optical depth l (the paper's "spatial variability"),
// conditioned on at least one scattering event (PHYSICS.md 1.5):
//  - `paper`: eq. 12 literally, P_MS = P(theta / k(l)) / N(l), k = sqrt(l / (1 - e^-l)),
//    N tabulated over log l so that P_MS integrates to 1 over the sphere;
//  - `exact`: the Poisson mixture sum_{n>=1} Pois(n | n>=1; l) HG(g^n), exact for HG because
//    the n-fold spherical self-convolution of HG(g) is HG(g^n).
// For the Gaussian phase function eq. 12 is self-consistent (a Gaussian of width mu k(l)),
// so both modes evaluate it that way; for the isotropic one P_MS = 1/(4 pi).
// theta is the total deflection between the two propagation directions, in [0, pi].
#pragma once
#include <vector>

#include "core/phase.h"

namespace pivol {

enum class MsPhaseMode { paper, exact };

// log(1 - e^-x) for x > 0, by Maechler's rule (PHYSICS.md section 2).
double log1mexp(double x);
// E[n | n >= 1] = l / (1 - e^-l) for Poisson(l), stable from l = 0 to l = 1e6.
double expected_events_given_one(double ell);
// Mean cosine of HG^(n) mixed by Pois(n | n>=1; l): (e^{-l(1-g)} - e^{-l}) / (1 - e^{-l}).
double ms_mean_cosine_exact(double g, double ell);

// sum_{n>=1} Pois(n | n>=1; l) HG(cos theta; g^(n + extra_orders)).
double poisson_hg_mixture(double g, int extra_orders, double cos_theta, double ell);

// The zonal convolution C(cos gamma; l) = int P_MS(d . (-d_v); l) P((-w_L) . d) dd of PHYSICS.md
// 1.7 (cos gamma = w_L . d_v), for the exact mixture: closed form sum Pois(n|n>=1) HG(g^(n+1)),
// tabulated on gamma = pi x^2 (dense where the lobe is narrow) and log l in [1e-4, 1e4]
// (bilinear). Isotropic: 1/(4 pi). Throws std::invalid_argument for other phase functions.
class MsAngularTable {
public:
    explicit MsAngularTable(const PhaseFunction& single);
    double eval(double cos_gamma, double ell) const;

private:
    static constexpr int k_gamma_entries = 257, k_ell_entries = 161;
    static constexpr double k_table_log_min = -9.210340371976184, k_table_log_max = 9.210340371976184;
    double m_g = 0.0;
    std::vector<float> m_values;
};

class MultipleScatteringPhase {
public:
    MultipleScatteringPhase(const PhaseFunction& single, MsPhaseMode mode);
    // P_MS at total deflection cos(theta) after scattering optical depth l (normalised).
    double eval(double cos_theta, double ell) const;
    MsPhaseMode mode() const { return m_mode; }

private:
    double eval_stretched(double theta, double ell) const;  // eq. 12 with the tabulated N
    double single_at_angle(double theta) const;             // P as a function of the angle
    double normalisation(double ell) const;

    PhaseFunction m_single;
    MsPhaseMode m_mode;
    double m_g = 0.0;
    bool m_isotropic = false, m_gaussian = false;
    std::vector<double> m_log_norm;  // log N(l) on a uniform grid in log l
};

}  // namespace pivol
