// Fresnel equations and interface sampling; see dielectric.h.
#include "core/scene/dielectric.h"

#include <algorithm>
#include <cmath>

namespace pivol {

namespace {

// Squared sine of the refracted angle by Snell's law, sin_t = sin_i / eta; >= 1 means total
// internal reflection.
double snell_sin2_t(double cos_i, double eta) { return std::max(0.0, 1.0 - cos_i * cos_i) / (eta * eta); }

}  // namespace

FresnelReflectance fresnel_polarised(double cos_i, double eta) {
    cos_i = std::clamp(cos_i, -1.0, 1.0);
    if (cos_i < 0.0) {  // seen from the other side
        eta = 1.0 / eta;
        cos_i = -cos_i;
    }
    const double sin2_t = snell_sin2_t(cos_i, eta);
    if (sin2_t >= 1.0) return {1.0, 1.0};
    const double cos_t = std::sqrt(1.0 - sin2_t);
    // Born & Wolf eq. 1.5.(21a), (21b) in relative index form (n_i = 1, n_t = eta).
    const double r_s = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    const double r_p = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    return {r_s * r_s, r_p * r_p};
}

DielectricSample sample_dielectric(const Vec3& dir, const Vec3& n, double eta, double u) {
    const double cos_i = std::min(1.0, -glm::dot(n, dir));
    if (u < fresnel_dielectric(cos_i, eta)) return {glm::normalize(dir + 2.0 * cos_i * n), false};
    // F < 1, so sin2_t < 1: the transmitted direction, tangential part scaled by 1 / eta.
    const double cos_t = std::sqrt(1.0 - snell_sin2_t(cos_i, eta));
    return {glm::normalize(dir / eta + (cos_i / eta - cos_t) * n), true};
}

}  // namespace pivol
