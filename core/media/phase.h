// Phase functions: isotropic, Henyey-Greenstein and the paper's Gaussian lobe.
//
// Direction convention: every direction is a *propagation* direction of light. The phase
// function's argument is cos(theta_s) = dot(w_in, w_out), where w_in is the direction light
// travelled before the scattering and w_out after it; cos = 1 is forward scattering
// (docs/physics.md section 0). All three are symmetric in (w_in, w_out), so sampling w_out around
// w_in and sampling an incident direction around -w_out (the adjoint, used from the camera)
// use the same routine.
#pragma once
#include <variant>

#include "core/base/math.h"

namespace pivol {

struct PhaseSample {
    Vec3 dir;      // sampled propagation direction
    double value;  // p(w_in, dir); equals the pdf for every phase function here
};

struct IsotropicPhase {
    double eval(const Vec3&, const Vec3&) const { return k_inv_4pi; }
    PhaseSample sample(const Vec3& w_in, const Vec2& u) const;
    double mean_cosine() const { return 0.0; }
};

// Henyey-Greenstein with |g| < 1, evaluated in the cancellation-free form of docs/physics.md
// section 2: denominator (1-g)^2 + g |u-v|^2 instead of 1 + g^2 - 2 g cos(theta).
struct HenyeyGreensteinPhase {
    double g;
    double eval(const Vec3& w_in, const Vec3& w_out) const;
    PhaseSample sample(const Vec3& w_in, const Vec2& u) const;
    double mean_cosine() const { return g; }
    // p at the angle whose 1 - cos(theta) is given: 1 + g^2 - 2 g cos = (1 - g)^2 + 2 g (1 - cos).
    double at(double one_minus_cos) const;
};

// The paper's Section 6 Gaussian phase function, read as P(theta) = exp(-theta^2/(2 mu^2))/N(mu)
// with theta in radians and N making it integrate to 1 over the sphere (docs/physics.md 1.5).
// Sampled exactly by rejection (see phase.cpp).
class GaussianPhase {
public:
    explicit GaussianPhase(double mu);
    double eval(const Vec3& w_in, const Vec3& w_out) const { return eval_theta(angle_between(w_in, w_out)); }
    double eval_theta(double theta) const;
    PhaseSample sample(const Vec3& w_in, const Vec2& u_first, class SampleStream& more) const;
    double mean_cosine() const { return m_mean_cosine; }
    double mu() const { return m_mu; }

private:
    double m_mu;
    double m_inv_norm;
    double m_mean_cosine;
};

class PhaseFunction {
public:
    using Kind = std::variant<IsotropicPhase, HenyeyGreensteinPhase, GaussianPhase>;
    PhaseFunction() : m_kind(IsotropicPhase{}) {}
    explicit PhaseFunction(Kind kind) : m_kind(kind) {}

    double eval(const Vec3& w_in, const Vec3& w_out) const {
        return std::visit([&](const auto& p) { return p.eval(w_in, w_out); }, m_kind);
    }
    // Samples w_out around w_in; Gaussian rejection draws further numbers from `stream`.
    PhaseSample sample(const Vec3& w_in, class SampleStream& stream) const;
    double mean_cosine() const {
        return std::visit([](const auto& p) { return p.mean_cosine(); }, m_kind);
    }
    const Kind& kind() const { return m_kind; }

private:
    Kind m_kind;
};

}  // namespace pivol
