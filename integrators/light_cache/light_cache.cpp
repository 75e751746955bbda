// Light cache construction and lookup.
#include "integrators/light_cache/light_cache.h"

#include <chrono>

#include "core/base/parallel.h"
#include "core/base/stop_request.h"

namespace pivol {

namespace {
// Padded by half a percent so that points on the boundary are strictly inside the node grid.
Bounds3 padded(const Bounds3& bounds) {
    const Vec3 pad =
        bounds.extent() * 0.005 + Vec3(1e-9 * (max_abs_component(bounds.lo) + max_abs_component(bounds.hi)) + 1e-300);
    return {bounds.lo - pad, bounds.hi + pad};
}

// Nodes per axis: `resolution` along the longest axis, in proportion along the others.
glm::ivec3 node_counts(const Bounds3& padded_bounds, int resolution) {
    const Vec3 ext = padded_bounds.extent();
    const double longest = max_component(ext);
    glm::ivec3 res;
    for (int a = 0; a < 3; ++a) res[a] = std::max(2, int(std::ceil(resolution * ext[a] / longest)));
    return res;
}
}  // namespace

uint64_t LightCache::estimate_bytes(const Bounds3& bounds, int resolution) {
    const glm::ivec3 n = node_counts(padded(bounds), resolution);
    return uint64_t(n.x) * n.y * n.z * 3 * sizeof(float);
}

LightCache::LightCache(const Bounds3& bounds, int resolution, const OpticalDepthFn& tau_to_light)
    : m_bounds(padded(bounds)), m_res(node_counts(m_bounds, resolution)) {
    const auto start = std::chrono::steady_clock::now();
    const Vec3 ext = m_bounds.extent();
    for (int a = 0; a < 3; ++a) m_inv_spacing[a] = (m_res[a] - 1) / ext[a];
    m_tau.resize(size_t(m_res.x) * m_res.y * m_res.z * 3);
    parallel_for_index(0, m_res.z, [&](int k) {
        poll_stop_request();
        Scratch scratch;
        for (int j = 0; j < m_res.y; ++j)
            for (int i = 0; i < m_res.x; ++i) {
                const Vec3 p = m_bounds.lo + Vec3(i, j, k) / m_inv_spacing;
                const RGB tau = tau_to_light(p, scratch);
                float* dst = &m_tau[((size_t(k) * m_res.y + j) * m_res.x + i) * 3];
                // Blocked nodes hold a large finite depth so that interpolation stays finite.
                for (int c = 0; c < 3; ++c) dst[c] = float(std::clamp(tau[c], -1e30, 1e30));
            }
    });
    m_build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

RGB LightCache::optical_depth(const Vec3& p) const {
    Vec3 u = (p - m_bounds.lo) * m_inv_spacing;
    u = glm::clamp(u, Vec3(0.0), Vec3(m_res - 1));
    const glm::ivec3 i0 = glm::min(glm::ivec3(glm::floor(u)), m_res - 2);
    const Vec3 w = u - Vec3(i0);
    RGB tau;
    for (int corner = 0; corner < 8; ++corner) {
        const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
        const double weight = (dx ? w.x : 1 - w.x) * (dy ? w.y : 1 - w.y) * (dz ? w.z : 1 - w.z);
        if (weight == 0.0) continue;
        const float* t = &m_tau[((size_t(i0.z + dz) * m_res.y + (i0.y + dy)) * m_res.x + (i0.x + dx)) * 3];
        tau += RGB(t[0], t[1], t[2]) * weight;
    }
    // Nodes outside the lit surface hold negative (extrapolated) depths; see LightCaches.
    for (int c = 0; c < 3; ++c) tau[c] = std::max(tau[c], 0.0);
    return tau;
}

}  // namespace pivol
