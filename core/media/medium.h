// A participating medium: a name, a phase function, its coefficients at unit density and a
// density field (core/media/density_field.h), sigma(x) = sigma_unit * density(x). A homogeneous
// medium is one whose field is 1 everywhere; a grid medium scales its per-channel coefficients
// by one voxel grid. Integrators ask the medium and its field, never which kind it is.
//
// A medium may take its single-scattering albedo from a texture over the texture coordinates of
// the surface where a path enters it (docs/physics.md 4.7): a textured translucent object, as
// production random-walk subsurface scattering renders it. Its extinction stays sigma_t
// everywhere (so transmittance, majorants and free flights do not change); a path's albedo is
// fixed where it enters, and one that did not enter through the surface (it started inside) takes
// the texture's mean, which unit() holds.
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "core/base/color.h"
#include "core/image/image_texture.h"
#include "core/media/density_field.h"
#include "core/media/phase.h"

namespace pivol {

struct Coefficients {
    RGB sigma_a, sigma_s;
    RGB sigma_t() const { return sigma_a + sigma_s; }
};

class Medium {
public:
    Medium(std::string name, PhaseFunction phase, Coefficients unit, std::shared_ptr<const DensityField> density,
           std::shared_ptr<const ImageTexture> albedo_texture = nullptr)
        : m_name(std::move(name)),
          m_phase(phase),
          m_unit(unit),
          m_density(std::move(density)),
          m_albedo_texture(std::move(albedo_texture)) {}

    // The same medium (name, density, albedo texture) with another phase function and unit().
    Medium with(PhaseFunction phase, Coefficients unit) const {
        Medium m = *this;
        m.m_phase = phase;
        m.m_unit = unit;
        return m;
    }
    const std::string& name() const { return m_name; }
    const PhaseFunction& phase() const { return m_phase; }
    // The coefficients where the density is 1 (everywhere, for a homogeneous medium).
    const Coefficients& unit() const { return m_unit; }
    // The similarity relation's reduced scattering coefficient where the density is 1,
    // (1 - g) sigma_s: forward scattering counted as none (docs/physics.md 7.2).
    RGB reduced_sigma_s() const { return m_unit.sigma_s * (1.0 - m_phase.mean_cosine()); }
    // 1 / sigma'_t = 1 / (sigma_a + (1 - g) sigma_s) in the most penetrating channel, at density 1.
    double longest_transport_mean_free_path() const { return 1.0 / (m_unit.sigma_a + reduced_sigma_s()).min(); }
    const DensityField& density() const { return *m_density; }
    bool uniform() const { return m_density->uniform(); }

    double density_at(const Vec3& p) const { return m_density->at(p); }
    Coefficients at(const Vec3& p) const {
        const double d = m_density->at(p);
        return {m_unit.sigma_a * d, m_unit.sigma_s * d};
    }
    // Whether the albedo comes from a texture at the entry point.
    bool textured() const { return m_albedo_texture != nullptr; }
    // The single-scattering albedo a path takes that enters at texture coordinates uv: the
    // texture's, or none for an untextured medium.
    std::optional<RGB> albedo_entering_at(const Vec2& uv) const {
        return textured() ? std::optional<RGB>(m_albedo_texture->lookup(uv)) : std::nullopt;
    }
    const ImageTexture& albedo_texture() const { return *m_albedo_texture; }
    // unit() for a path of this albedo (none: the medium's own, for a path that did not enter a
    // textured medium through its surface).
    Coefficients unit_for(const std::optional<RGB>& albedo) const {
        if (!albedo || !textured()) return m_unit;
        const RGB sigma_t = m_unit.sigma_t();
        return {sigma_t * (RGB(1.0) - *albedo), sigma_t * *albedo};
    }
    bool scatters() const { return max_sigma_s().max() > 0.0; }
    RGB max_sigma_s() const { return m_unit.sigma_s * m_density->max_value(); }

private:
    std::string m_name;
    PhaseFunction m_phase;
    Coefficients m_unit;
    std::shared_ptr<const DensityField> m_density;
    std::shared_ptr<const ImageTexture> m_albedo_texture;  // single-scattering albedos; null: unit()'s
};

}  // namespace pivol
