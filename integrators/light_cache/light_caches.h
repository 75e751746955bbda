// The light caches of a scene: one per (delta light, scattering medium region) pair, each
// holding the optical depth towards its light (light_cache.h), built from whole-scene optical
// depths with the boundary extrapolation that keeps interpolation exact across lit faces.
#pragma once
#include <memory>
#include <vector>

#include "accel/scene_transmittance.h"
#include "integrators/light_cache/light_cache.h"

namespace pivol {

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
