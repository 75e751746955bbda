// Transmittance through every medium and boundary between two points of the scene, and the
// light caches built from it.
#pragma once
#include <memory>
#include <vector>

#include "accel/scene_accel.h"
#include "core/light_cache.h"
#include "core/transmittance.h"

namespace pivol {

// Optical depth along ray for t in (0, t_max), deterministic (analytic / quadrature);
// infinite when an opaque surface blocks the way.
RGB scene_optical_depth(const Scene& scene, const SceneAccel& accel, const Ray& ray, double t_max);

// Transmittance along the ray with the chosen estimator; 0 when blocked.
RGB scene_transmittance(const Scene& scene, const SceneAccel& accel, const Ray& ray, double t_max,
                        TransmittanceMethod method, SampleStream& stream);

// Light caches, one per (delta light, medium region) pair, built only for the regions in
// `wanted` whose medium scatters (a light cache serves single and multiple scattering only).
class LightCaches {
public:
    // resolution 0: automatic
    LightCaches(const Scene& scene, const SceneAccel& accel, int resolution, const std::vector<bool>& wanted);
    const LightCache* get(int light, int region) const { return m_caches[size_t(light) * m_regions + region].get(); }
    size_t memory_bytes() const;
    double build_seconds() const;
    int count() const;
    glm::ivec3 first_resolution() const;

private:
    size_t m_regions;
    std::vector<std::unique_ptr<LightCache>> m_caches;
};

// The automatic cache resolution along the region's longest axis: the grid's own voxel
// count for grid media, capped at 64; 64 for homogeneous media.
int automatic_cache_resolution(const Scene& scene, int region);

}  // namespace pivol
