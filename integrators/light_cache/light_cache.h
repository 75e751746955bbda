// The light cache: the paper's "simplified deep shadow map" (Premoze et al. 2003, Sec. 5.1).
// For one delta light and one medium region, the optical depth towards the light is computed
// once on a regular grid of nodes over the region's bounds, and looked up trilinearly.
// Optical depth, not transmittance, is interpolated: it varies roughly linearly through a
// medium, whereas exp(-tau) over a cell of optical depth ~5 would be badly interpolated.
// The depth function may return negative values outside the medium (an extrapolation that
// keeps interpolation exact across a lit surface); lookups clamp at zero.
// Biased by the resolution; integrators can switch it off to measure that bias.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "core/base/color.h"
#include "core/base/math.h"
#include "core/base/scratch.h"

namespace pivol {

class LightCache {
public:
    using OpticalDepthFn = std::function<RGB(const Vec3& p, Scratch& scratch)>;
    // Evaluates `tau_to_light` at every node, in parallel (TBB), with a scratch per slice of nodes.
    LightCache(const Bounds3& bounds, int resolution_longest_axis, const OpticalDepthFn& tau_to_light);
    // What such a cache holds, for checking before it is built; equals memory_bytes() then.
    static uint64_t estimate_bytes(const Bounds3& bounds, int resolution_longest_axis);

    RGB optical_depth(const Vec3& p) const;
    RGB transmittance(const Vec3& p) const { return exp_neg(optical_depth(p)); }

    glm::ivec3 resolution() const { return m_res; }
    size_t memory_bytes() const { return m_tau.size() * sizeof(float); }
    double build_seconds() const { return m_build_seconds; }

private:
    Bounds3 m_bounds;
    glm::ivec3 m_res;
    Vec3 m_inv_spacing;
    std::vector<float> m_tau;  // 3 floats per node, x fastest
    double m_build_seconds = 0.0;
};

}  // namespace pivol
