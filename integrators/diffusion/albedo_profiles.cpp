// Diffusion profiles over a texture's albedos; see albedo_profiles.h.
#include "integrators/diffusion/albedo_profiles.h"

#include <algorithm>
#include <cmath>

#include "core/base/parallel.h"

namespace pivol {

RGB BlendedProfile::exitance(double r) const {
    RGB R;
    for (int c = 0; c < 3; ++c) {
        const Channel& ch = m_channels[c];
        R[c] = (1.0 - ch.f) * ch.lo->exitance(r)[c] + (ch.f > 0.0 ? ch.f * ch.hi->exitance(r)[c] : 0.0);
    }
    return R;
}

double BlendedProfile::sample_radius(int channel, double u) const {
    const Channel& ch = m_channels[channel];
    // u picks the level and, rescaled, the radius within it.
    if (u < 1.0 - ch.f) return ch.lo->sample_radius(channel, u / (1.0 - ch.f));
    return ch.hi->sample_radius(channel, std::min((u - (1.0 - ch.f)) / ch.f, 1.0));
}

double BlendedProfile::pdf_radius(int channel, double r) const {
    const Channel& ch = m_channels[channel];
    return (1.0 - ch.f) * ch.lo->pdf_radius(channel, r) + (ch.f > 0.0 ? ch.f * ch.hi->pdf_radius(channel, r) : 0.0);
}

double BlendedProfile::max_radius(int channel) const {
    const Channel& ch = m_channels[channel];
    return ch.f > 0.0 ? std::max(ch.lo->max_radius(channel), ch.hi->max_radius(channel)) : ch.lo->max_radius(channel);
}

AlbedoProfiles::AlbedoProfiles(const Medium& medium, const DiffusionBoundary& boundary) {
    if (!medium.textured()) {
        m_levels.push_back(std::make_unique<DiffusionProfile>(medium.unit(), medium.phase(), boundary));
        return;
    }
    const ImageTexture& albedos = medium.albedo_texture();
    m_x_lo = std::sqrt(std::max(0.0, 1.0 - albedos.max_value().max()));
    const double x_hi = std::sqrt(std::max(0.0, 1.0 - albedos.min_value().min()));
    const int n = x_hi > m_x_lo ? k_textured_levels : 1;
    m_dx = n > 1 ? (x_hi - m_x_lo) / (n - 1) : 0.0;
    m_levels.resize(n);
    const RGB sigma_t = medium.unit().sigma_t();
    parallel_for_index(0, n, [&](int k) {
        const double x = m_x_lo + double(k) * m_dx, albedo = std::max(0.0, 1.0 - x * x);
        const Coefficients level{sigma_t * (1.0 - albedo), sigma_t * albedo};
        m_levels[k] = std::make_unique<DiffusionProfile>(level, medium.phase(), boundary);
    });
}

BlendedProfile AlbedoProfiles::at(const std::optional<RGB>& albedo) const {
    std::array<BlendedProfile::Channel, 3> channels;
    for (int c = 0; c < 3; ++c) {
        if (!albedo || m_levels.size() == 1) {
            channels[c] = {m_levels[0].get(), m_levels[0].get(), 0.0};
            continue;
        }
        const double x = std::sqrt(std::max(0.0, 1.0 - (*albedo)[c]));
        const double position = std::clamp((x - m_x_lo) / m_dx, 0.0, double(m_levels.size() - 1));
        const size_t k = std::min(size_t(position), m_levels.size() - 2);
        channels[c] = {m_levels[k].get(), m_levels[k + 1].get(), position - double(k)};
    }
    return BlendedProfile(channels);
}

size_t AlbedoProfiles::memory_bytes() const {
    size_t bytes = 0;
    for (const auto& level : m_levels) bytes += level->memory_bytes();
    return bytes;
}

}  // namespace pivol
