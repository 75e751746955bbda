// Dwivedi guiding of walks towards the nearest surface; see zero_variance_guide.h.
#include "integrators/walk/zero_variance_guide.h"

#include <algorithm>
#include <cmath>

#include "core/base/rng.h"

namespace pivol {

namespace {
// The tilt's bound: 1 + b mu stays positive for every direction, so the guided density covers
// the sphere, and the rejection sampler accepts at least (1 - b g)/(1 + b) of its tries.
constexpr double k_max_tilt = 0.9;
// Below this tilt the guide barely changes the walk (skim milk's albedo, near 1, stays below it):
// not worth its cost.
constexpr double k_inert_tilt = 0.2;
}  // namespace

double dwivedi_inverse_eigenvalue(double albedo) {
    if (!(albedo < 1.0)) return 0.0;
    if (!(albedo > 0.0)) return 1.0;
    // atanh(x)/x rises from 1 at x = 0 to infinity at x = 1: bisection to double precision.
    const double target = 1.0 / albedo;
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 64; ++i) {
        const double x = 0.5 * (lo + hi);
        (x > 0.0 && std::atanh(x) / x < target ? lo : hi) = x;
    }
    return 0.5 * (lo + hi);
}

ZeroVarianceGuide::ZeroVarianceGuide(const Coefficients& coefficients, const PhaseFunction& phase)
    : m_phase(phase), m_sigma_t(coefficients.sigma_t()), m_g(phase.mean_cosine()) {
    double albedo = 0.0;
    for (int c = 0; c < 3; ++c)
        if (m_sigma_t[c] > 0.0) albedo = std::max(albedo, coefficients.sigma_s[c] / m_sigma_t[c]);
    // The similarity-reduced problem (docs/physics.md 3.2): its albedo and transport extinction.
    const double transport = 1.0 - albedo * m_g;
    const double reduced_albedo = transport > 0.0 ? albedo * (1.0 - m_g) / transport : 1.0;
    m_stretch = transport * dwivedi_inverse_eigenvalue(reduced_albedo);
    m_tilt = m_stretch > 0.0 ? std::min(k_max_tilt, m_stretch / (1.0 - m_g)) : 0.0;
}

bool ZeroVarianceGuide::inert() const { return m_tilt < k_inert_tilt; }

Vec3 ZeroVarianceGuide::sample_direction(const Vec3& w_in, const Vec3& to_surface, SampleStream& stream) const {
    for (;;) {
        const Vec3 w = m_phase.sample(w_in, stream).dir;
        if (stream.next() * (1.0 + m_tilt) < 1.0 + m_tilt * glm::dot(w, to_surface)) return w;
    }
}

double ZeroVarianceGuide::direction_ratio(const Vec3& w_in, const Vec3& w, const Vec3& to_surface) const {
    return (1.0 + m_tilt * glm::dot(w, to_surface)) / (1.0 + m_tilt * m_g * glm::dot(w_in, to_surface));
}

RGB ZeroVarianceGuide::stretched_sigma_t(const Vec3& w, const Vec3& to_surface) const {
    return m_sigma_t * (1.0 - m_stretch * glm::dot(w, to_surface));
}

}  // namespace pivol
