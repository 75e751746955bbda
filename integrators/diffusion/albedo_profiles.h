// Diffusion profiles (diffusion_profile.h) of a medium whose surface points each have their own
// albedo: a textured medium (core/media/medium.h). The profile is tabulated at a few albedos
// spread uniformly in x = sqrt(1 - albedo) (in which multiple scattering varies smoothly, as for
// the reflectance inversion of core/media/slab_reflectance.h) over the texture's range, and a
// point's profile is interpolated linearly in x per channel between the two levels around its
// albedo, as pbrt-v4's tabulated BSSRDF interpolates its profiles in albedo (TabulatedBSSRDF).
// The extinction is the medium's in every level. An untextured medium has one level, its own.
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "integrators/diffusion/diffusion_profile.h"

namespace pivol {

// The profile at one surface point: per channel a blend of two levels (weights 1 - f and f).
// Sampling picks a level by its weight, so the radius density is the blend of theirs.
class BlendedProfile {
public:
    struct Channel {
        const DiffusionProfile *lo, *hi;
        double f;  // hi's weight
    };
    explicit BlendedProfile(const std::array<Channel, 3>& channels) : m_channels(channels) {}

    RGB exitance(double r) const;
    double sample_radius(int channel, double u) const;
    double pdf_radius(int channel, double r) const;
    double max_radius(int channel) const;

private:
    std::array<Channel, 3> m_channels;
};

class AlbedoProfiles {
public:
    // Levels enough to follow a texture's albedos closely (interpolation error: tests).
    static constexpr int k_textured_levels = 16;

    AlbedoProfiles(const Medium& medium, const DiffusionBoundary& boundary);

    // The profile where the albedo is `albedo` (none: the medium's own, unit()).
    BlendedProfile at(const std::optional<RGB>& albedo) const;
    int levels() const { return int(m_levels.size()); }
    size_t memory_bytes() const;

private:
    // Level k has albedo 1 - x_k^2 in every channel, x_k = m_x_lo + k m_dx.
    double m_x_lo = 0.0, m_dx = 0.0;
    std::vector<std::unique_ptr<DiffusionProfile>> m_levels;
};

}  // namespace pivol
