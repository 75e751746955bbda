// Photon beam diffusion profiles, tabulated.
#include "integrators/diffusion/diffusion_profile.h"

#include <algorithm>
#include <cmath>

namespace pivol {

namespace {
constexpr int k_beam_depths = 100;       // quadrature points along the beam (as Habel et al., pbrt-v4)
constexpr int k_radii = 480;             // table cells per channel
constexpr double k_smallest = 1e-4;      // first radius, in transport mean free paths 1/sigma'_t
constexpr double k_largest = 1e4;        // last radius considered, in transport mean free paths
constexpr double k_kept_mass = 0.99995;  // the table ends where 2 pi r R(r) has this much of its mass
}  // namespace

DipoleSurfaceField dipole_surface_field(double r, double z_real, double z_virtual, double D, double sigma_tr) {
    const double dr = std::sqrt(r * r + z_real * z_real), dv = std::sqrt(r * r + z_virtual * z_virtual);
    const double er = std::exp(-sigma_tr * dr), ev = std::exp(-sigma_tr * dv);
    return {k_inv_4pi / D * (er / dr - ev / dv), k_inv_4pi * (z_real * (1.0 + sigma_tr * dr) * er / (dr * dr * dr) +
                                                              z_virtual * (1.0 + sigma_tr * dv) * ev / (dv * dv * dv))};
}

double grosjean_coefficient(double sigma_a, double sigma_s_reduced) {
    const double sigma_t_reduced = sigma_a + sigma_s_reduced;
    return (2.0 * sigma_a + sigma_s_reduced) / (3.0 * sigma_t_reduced * sigma_t_reduced);
}

double beam_diffusion_exitance(double sigma_a, double sigma_s, double g, double r, const DiffusionBoundary& boundary) {
    const double sigma_s_reduced = sigma_s * (1.0 - g), sigma_t_reduced = sigma_a + sigma_s_reduced;
    if (!(sigma_t_reduced > 0.0)) return 0.0;
    const double albedo_reduced = sigma_s_reduced / sigma_t_reduced;
    const double D = grosjean_coefficient(sigma_a, sigma_s_reduced);
    const double sigma_tr = std::sqrt(sigma_a / D);
    const double z_extrapolated = 2.0 * boundary.A() * D;
    const double c_phi = boundary.fluence_weight(), c_e = boundary.flux_weight();
    double sum = 0.0;
    for (int i = 0; i < k_beam_depths; ++i) {
        // Depth of the first scattering, stratified over the beam's exponential.
        const double z = -std::log1p(-(i + 0.5) / k_beam_depths) / sigma_t_reduced;
        const DipoleSurfaceField f = dipole_surface_field(r, z, z + 2.0 * z_extrapolated, D, sigma_tr);
        // Habel et al.'s correction kappa for the dipole's overestimate close to the entry
        // point, and the squared reduced albedo of their multiple-scattering term (as pbrt-v4).
        const double kappa = 1.0 - std::exp(-2.0 * sigma_t_reduced * (std::sqrt(r * r + z * z) + z));
        sum += kappa * albedo_reduced * albedo_reduced * (c_phi * f.fluence + c_e * f.flux);
    }
    return sum / k_beam_depths;
}

double classical_dipole_exitance(double sigma_a, double sigma_s, double g, double r, double A) {
    const double sigma_s_reduced = sigma_s * (1.0 - g), sigma_t_reduced = sigma_a + sigma_s_reduced;
    const double D = 1.0 / (3.0 * sigma_t_reduced), z_real = 1.0 / sigma_t_reduced;
    const double sigma_tr = std::sqrt(3.0 * sigma_a * sigma_t_reduced);
    const double albedo_reduced = sigma_s_reduced / sigma_t_reduced;
    return albedo_reduced * dipole_surface_field(r, z_real, z_real + 4.0 * A * D, D, sigma_tr).flux;
}

double classical_dipole_total_reflectance(double reduced_albedo, double A) {
    const double s = std::sqrt(3.0 * (1.0 - reduced_albedo));
    return 0.5 * reduced_albedo * (1.0 + std::exp(-4.0 / 3.0 * A * s)) * std::exp(-s);
}

double single_scattering_reflectance(double albedo, const PhaseFunction& phase, const DiffusionBoundary& boundary) {
    constexpr int n = 4096;  // midpoint rule in mu; the integrand is smooth
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        const double mu = (i + 0.5) / n;
        sum += phase.eval(Vec3(0, 0, -1), Vec3(std::sqrt(1.0 - mu * mu), 0.0, mu)) * mu / (1.0 + mu) *
               boundary.transmittance_from_inside(mu);
    }
    return albedo * sum * 2.0 * k_pi / n;
}

double diffuse_single_scattering_reflectance(double albedo, const PhaseFunction& phase,
                                             const DiffusionBoundary& boundary) {
    constexpr int n = 64;  // midpoint rule in mu0, mu and the azimuth
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        // mu0 outside; the entering power's share 2 mu0 (1 - F) / c arrives at mu0' inside.
        const double mu0_outside = (i + 0.5) / n, mu0 = boundary.inside_cosine(mu0_outside);
        const double entering = 2.0 * mu0_outside * boundary.exit_weight(mu0_outside);
        const Vec3 in(std::sqrt(1.0 - mu0 * mu0), 0.0, -mu0);
        for (int j = 0; j < n; ++j) {
            const double mu = (j + 0.5) / n, sin_theta = std::sqrt(1.0 - mu * mu);
            for (int k = 0; k < n; ++k) {
                const double phi = 2.0 * k_pi * (k + 0.5) / n;
                const Vec3 out(sin_theta * std::cos(phi), sin_theta * std::sin(phi), mu);
                sum += entering * phase.eval(in, out) * mu / (mu + mu0) * boundary.transmittance_from_inside(mu);
            }
        }
    }
    return albedo * sum * 2.0 * k_pi / (double(n) * n * n);
}

DiffusionProfile::DiffusionProfile(const Coefficients& sigma, const PhaseFunction& phase,
                                   const DiffusionBoundary& boundary) {
    const double g = phase.mean_cosine();
    for (int c = 0; c < 3; ++c) {
        std::vector<double>&radii = m_radii[c], &values = m_values[c], &cdf = m_cdf[c];
        const double mfp = 1.0 / std::max(sigma.sigma_a[c] + sigma.sigma_s[c] * (1.0 - g), 1e-300);
        radii = {0.0};
        const double ratio = std::pow(k_largest / k_smallest, 1.0 / (k_radii - 1));
        for (int k = 0; k < k_radii; ++k) radii.push_back(k_smallest * mfp * std::pow(ratio, k));
        values.clear();
        for (double r : radii)
            values.push_back(beam_diffusion_exitance(sigma.sigma_a[c], sigma.sigma_s[c], g, r, boundary));
        cdf = {0.0};
        for (size_t k = 1; k < radii.size(); ++k)
            cdf.push_back(cdf.back() +
                          k_pi * (radii[k] - radii[k - 1]) * (radii[k - 1] * values[k - 1] + radii[k] * values[k]));
        m_total[c] = cdf.back();
        // Keep the radii that hold all but a sliver of the mass: the probes then stay short.
        size_t last = 1;
        while (last + 1 < radii.size() && cdf[last] < k_kept_mass * m_total[c]) ++last;
        radii.resize(last + 1);
        values.resize(last + 1);
        cdf.resize(last + 1);
        m_total[c] = cdf.back();
        for (double& p : cdf) p = m_total[c] > 0.0 ? p / m_total[c] : 0.0;
        const double sigma_t = sigma.sigma_a[c] + sigma.sigma_s[c];
        const double albedo = sigma_t > 0.0 ? sigma.sigma_s[c] / sigma_t : 0.0;
        const double cap = std::max(0.0, 1.0 - single_scattering_reflectance(albedo, phase, boundary));
        if (m_total[c] > cap) {  // the energy cap (see the header); the shape is kept
            for (double& v : values) v *= cap / m_total[c];
            m_total[c] = cap;
        }
    }
}

RGB DiffusionProfile::exitance(double r) const {
    RGB R;
    for (int c = 0; c < 3; ++c) {
        const std::vector<double>& radii = m_radii[c];
        if (!(r < radii.back())) continue;
        const size_t k = size_t(std::upper_bound(radii.begin(), radii.end(), r) - radii.begin()) - 1;
        const double f = (r - radii[k]) / (radii[k + 1] - radii[k]);
        R[c] = (1.0 - f) * m_values[c][k] + f * m_values[c][k + 1];
    }
    return R;
}

double DiffusionProfile::sample_radius(int channel, double u) const {
    const std::vector<double>&cdf = m_cdf[channel], &radii = m_radii[channel];
    const size_t k = std::min(size_t(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin()), cdf.size() - 1) - 1;
    const double mass = cdf[k + 1] - cdf[k];
    const double f = mass > 0.0 ? (u - cdf[k]) / mass : 0.5;
    return radii[k] + std::clamp(f, 0.0, 1.0) * (radii[k + 1] - radii[k]);
}

double DiffusionProfile::pdf_radius(int channel, double r) const {
    const std::vector<double>&cdf = m_cdf[channel], &radii = m_radii[channel];
    if (!(r >= 0.0 && r < radii.back())) return 0.0;
    const size_t k = size_t(std::upper_bound(radii.begin(), radii.end(), r) - radii.begin()) - 1;
    return (cdf[k + 1] - cdf[k]) / (radii[k + 1] - radii[k]);
}

size_t DiffusionProfile::memory_bytes() const {
    size_t n = 0;
    for (int c = 0; c < 3; ++c) n += m_radii[c].size() + m_values[c].size() + m_cdf[c].size();
    return n * sizeof(double);
}

}  // namespace pivol
