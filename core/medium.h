// Participating media shared by every integrator: a closed set (homogeneous, grid) held in a
// std::variant, so the per-lookup path has no virtual call. A grid medium's coefficients are a
// per-channel constant times one density field, sigma(x) = sigma_per_density * density(x).
#pragma once
#include <memory>
#include <string>
#include <variant>

#include "core/color.h"
#include "core/density_grid.h"
#include "core/phase.h"

namespace pivol {

struct Coefficients {
    RGB sigma_a, sigma_s;
    RGB sigma_t() const { return sigma_a + sigma_s; }
};

struct HomogeneousMedium {
    Coefficients sigma;
};

struct GridMedium {
    std::shared_ptr<const DensityGrid> density;
    Coefficients sigma_per_density;  // already multiplied by the density scale
    std::string source;              // "vdb FILE:GRID" or "noise (baked N^3)", for statistics
    double load_seconds = 0.0;
};

class Medium {
public:
    Medium(std::string name, PhaseFunction phase, std::variant<HomogeneousMedium, GridMedium> kind)
        : m_name(std::move(name)), m_phase(phase), m_kind(std::move(kind)) {}

    const std::string& name() const { return m_name; }
    const PhaseFunction& phase() const { return m_phase; }
    bool is_homogeneous() const { return std::holds_alternative<HomogeneousMedium>(m_kind); }
    const HomogeneousMedium* homogeneous() const { return std::get_if<HomogeneousMedium>(&m_kind); }
    const GridMedium* grid() const { return std::get_if<GridMedium>(&m_kind); }

    Coefficients at(const Vec3& p) const {
        if (const auto* h = homogeneous()) return h->sigma;
        const GridMedium& g = std::get<GridMedium>(m_kind);
        const double d = g.density->lookup_world(p);
        return {g.sigma_per_density.sigma_a * d, g.sigma_per_density.sigma_s * d};
    }
    bool scatters() const { return max_sigma_s().max() > 0.0; }
    RGB max_sigma_s() const {
        if (const auto* h = homogeneous()) return h->sigma.sigma_s;
        const GridMedium& g = std::get<GridMedium>(m_kind);
        return g.sigma_per_density.sigma_s * g.density->max_value();
    }

private:
    std::string m_name;
    PhaseFunction m_phase;
    std::variant<HomogeneousMedium, GridMedium> m_kind;
};

}  // namespace pivol
