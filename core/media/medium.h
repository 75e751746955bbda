// A participating medium: a name, a phase function, its coefficients at unit density and a
// density field (core/media/density_field.h), sigma(x) = sigma_unit * density(x). A homogeneous
// medium is one whose field is 1 everywhere; a grid medium scales its per-channel coefficients
// by one voxel grid. Integrators ask the medium and its field, never which kind it is.
#pragma once
#include <memory>
#include <string>

#include "core/base/color.h"
#include "core/media/density_field.h"
#include "core/media/phase.h"

namespace pivol {

struct Coefficients {
    RGB sigma_a, sigma_s;
    RGB sigma_t() const { return sigma_a + sigma_s; }
};

class Medium {
public:
    Medium(std::string name, PhaseFunction phase, Coefficients unit, std::shared_ptr<const DensityField> density)
        : m_name(std::move(name)), m_phase(phase), m_unit(unit), m_density(std::move(density)) {}

    const std::string& name() const { return m_name; }
    const PhaseFunction& phase() const { return m_phase; }
    // The coefficients where the density is 1 (everywhere, for a homogeneous medium).
    const Coefficients& unit() const { return m_unit; }
    // The similarity relation's reduced scattering coefficient where the density is 1,
    // (1 - g) sigma_s: forward scattering counted as none (docs/physics.md 7.2).
    RGB reduced_sigma_s() const { return m_unit.sigma_s * (1.0 - m_phase.mean_cosine()); }
    const DensityField& density() const { return *m_density; }
    bool uniform() const { return m_density->uniform(); }

    double density_at(const Vec3& p) const { return m_density->at(p); }
    Coefficients at(const Vec3& p) const {
        const double d = m_density->at(p);
        return {m_unit.sigma_a * d, m_unit.sigma_s * d};
    }
    bool scatters() const { return max_sigma_s().max() > 0.0; }
    RGB max_sigma_s() const { return m_unit.sigma_s * m_density->max_value(); }

private:
    std::string m_name;
    PhaseFunction m_phase;
    Coefficients m_unit;
    std::shared_ptr<const DensityField> m_density;
};

}  // namespace pivol
