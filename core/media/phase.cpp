// Phase function evaluation and sampling (formulas: docs/physics.md section 2).
#include "core/media/phase.h"

#include "core/base/rng.h"
#include "core/base/sampling.h"

namespace pivol {

PhaseSample IsotropicPhase::sample(const Vec3&, const Vec2& u) const { return {sample_uniform_sphere(u), k_inv_4pi}; }

double HenyeyGreensteinPhase::at(double one_minus_cos) const {
    const double one_minus_g = 1.0 - g;
    const double denom = one_minus_g * one_minus_g + 2.0 * g * one_minus_cos;
    return (1.0 - g * g) * k_inv_4pi / (denom * std::sqrt(denom));
}

// |w_in - w_out|^2 = 2 (1 - cos): no cancellation near the forward peak.
double HenyeyGreensteinPhase::eval(const Vec3& w_in, const Vec3& w_out) const {
    const Vec3 d = w_in - w_out;
    return at(0.5 * glm::dot(d, d));
}

// Inversion of the HG cdf, rewritten as 1 - cos(theta) = (1-g)(1-u)(s+1-g)/(1-g+2gu) with
// s = (1-g^2)/(1-g+2gu): no cancellation as g -> 1 (docs/physics.md section 2).
PhaseSample HenyeyGreensteinPhase::sample(const Vec3& w_in, const Vec2& u) const {
    double one_minus_cos;
    if (std::abs(g) < 1e-3) {
        one_minus_cos = 2.0 * u.x;
    } else {
        const double one_minus_g = 1.0 - g;
        const double denom = one_minus_g + 2.0 * g * u.x;
        const double s = (1.0 - g * g) / denom;
        one_minus_cos = one_minus_g * (1.0 - u.x) * (s + one_minus_g) / denom;
    }
    return {direction_around(w_in, one_minus_cos, u.y), at(one_minus_cos)};
}

namespace {
// Composite Simpson over theta in [0, theta_max] of f(theta) * sin(theta) * 2 pi.
template <typename F>
double integrate_over_sphere(F f, double theta_max) {
    const int n = 4096;
    const double h = theta_max / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double theta = i * h;
        const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += w * f(theta) * std::sin(theta);
    }
    return 2.0 * k_pi * sum * h / 3.0;
}
}  // namespace

GaussianPhase::GaussianPhase(double mu) : m_mu(mu) {
    const double theta_max = std::min(k_pi, 40.0 * mu);  // exp(-800) beyond: nothing left
    auto lobe = [mu](double theta) { return std::exp(-theta * theta / (2.0 * mu * mu)); };
    const double norm = integrate_over_sphere(lobe, theta_max);
    m_inv_norm = 1.0 / norm;
    m_mean_cosine = integrate_over_sphere([&](double t) { return lobe(t) * std::cos(t); }, theta_max) / norm;
}

double GaussianPhase::eval_theta(double theta) const {
    return std::exp(-theta * theta / (2.0 * m_mu * m_mu)) * m_inv_norm;
}

// Exact rejection sampling of the density exp(-theta^2/(2 mu^2)) sin(theta) on [0, pi].
// Narrow lobes (mu < 1) propose theta from the Rayleigh density theta exp(-theta^2/(2mu^2))
// and accept with sin(theta)/theta <= 1; wide lobes propose uniform directions and accept
// with the Gaussian factor <= 1. After 256 rejections (probability below 1e-40 for the
// allowed mu) the last proposal is kept, a bias far below any Monte Carlo noise.
PhaseSample GaussianPhase::sample(const Vec3& w_in, const Vec2& u_first, SampleStream& more) const {
    Vec2 u = u_first;
    double theta = 0.0;
    for (int attempt = 0; attempt < 256; ++attempt) {
        if (m_mu < 1.0) {
            theta = m_mu * std::sqrt(2.0 * sample_unit_exponential(u.x));
            if (theta <= k_pi && u.y * theta <= std::sin(theta)) break;
        } else {
            theta = std::acos(1.0 - 2.0 * u.x);
            if (u.y <= std::exp(-theta * theta / (2.0 * m_mu * m_mu))) break;
        }
        u = more.next2();
    }
    theta = std::min(theta, k_pi);
    const double one_minus_cos = 2.0 * std::sin(0.5 * theta) * std::sin(0.5 * theta);
    const Vec3 dir = direction_around(w_in, one_minus_cos, more.next());
    return {dir, eval_theta(theta)};
}

PhaseSample PhaseFunction::sample(const Vec3& w_in, SampleStream& stream) const {
    const Vec2 u = stream.next2();
    if (const auto* gauss = std::get_if<GaussianPhase>(&m_kind)) return gauss->sample(w_in, u, stream);
    return std::visit(
        [&](const auto& p) -> PhaseSample {
            if constexpr (std::is_same_v<std::decay_t<decltype(p)>, GaussianPhase>)
                return {};
            else
                return p.sample(w_in, u);
        },
        m_kind);
}

}  // namespace pivol
