// Fresnel moments of a diffusing object's boundary; see diffusion_boundary.h.
#include "integrators/diffusion/diffusion_boundary.h"

#include <cmath>

#include "core/scene/dielectric.h"

namespace pivol {

double fresnel_moment(double eta, int i) {
    // Below the critical cosine mu_c (met from the denser side) F = 1: that part in closed form.
    // Above it F - 1 grows as sqrt(mu - mu_c), so mu = mu_c + (1 - mu_c) t^2 makes the integrand
    // smooth in t, and the midpoint rule's error falls as 1/n^2 (below 1e-10 here).
    const double mu_c = eta < 1.0 ? std::sqrt(1.0 - eta * eta) : 0.0;
    constexpr int n = 1 << 16;
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
        const double t = (k + 0.5) / n, mu = mu_c + (1.0 - mu_c) * t * t;
        sum += fresnel_dielectric(mu, eta) * std::pow(mu, i) * 2.0 * (1.0 - mu_c) * t;
    }
    return std::pow(mu_c, i + 1) / (i + 1) + sum / n;
}

DiffusionBoundary DiffusionBoundary::dielectric(double eta) {
    // Met from inside, the index beyond is 1: fresnel_dielectric's eta is 1 / eta.
    return {eta, fresnel_moment(1.0 / eta, 1), fresnel_moment(1.0 / eta, 2), fresnel_moment(eta, 1)};
}

double DiffusionBoundary::transmittance(double mu_outside) const {
    return index_matched() ? 1.0 : 1.0 - fresnel_dielectric(mu_outside, eta);
}

double DiffusionBoundary::transmittance_from_inside(double mu_inside) const {
    return index_matched() ? 1.0 : 1.0 - fresnel_dielectric(mu_inside, 1.0 / eta);
}

double DiffusionBoundary::inside_cosine(double mu_outside) const {
    return index_matched() ? mu_outside : std::sqrt(1.0 - (1.0 - mu_outside * mu_outside) / (eta * eta));
}

DiffusionBoundary region_boundary(const Scene& scene, int region) {
    const int shape = scene.regions[region].shape;
    const DielectricMaterial* interface = shape >= 0 ? scene.shapes[shape].dielectric() : nullptr;
    if (!interface) return {};
    const double ior = interface->ior;
    return ior == 1.0 ? DiffusionBoundary{} : DiffusionBoundary::dielectric(ior);
}

}  // namespace pivol
