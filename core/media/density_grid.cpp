// Dense density grid: trilinear lookup and majorant construction.
#include "core/media/density_grid.h"

#include <cmath>

#include "core/base/stats.h"

namespace pivol {

DensityGrid::DensityGrid(glm::ivec3 dims, std::vector<float> values, const Mat4& index_to_world)
    : m_dims(dims),
      m_values(std::move(values)),
      m_index_to_world(index_to_world),
      m_world_to_index(glm::inverse(index_to_world)) {
    for (float v : m_values) {
        m_max_value = std::max(m_max_value, double(v));
        m_nonzero += v != 0.0f;
    }
    build_majorant();
}

double DensityGrid::lookup_index(const Vec3& idx) const {
    ++thread_counters().medium_lookups;
    const Vec3 f = glm::floor(idx);
    const glm::ivec3 i0(f);
    if (!(idx.x >= 0.0 && idx.y >= 0.0 && idx.z >= 0.0) || i0.x >= m_dims.x - 1 || i0.y >= m_dims.y - 1 ||
        i0.z >= m_dims.z - 1)
        return 0.0;  // padding is zero, so the trilinear density is zero out here too
    const Vec3 w = idx - f;
    const size_t sx = 1, sy = size_t(m_dims.x), sz = size_t(m_dims.x) * m_dims.y;
    const float* v = &m_values[i0.z * sz + i0.y * sy + i0.x];
    const double c00 = v[0] + w.x * (v[sx] - v[0]);
    const double c10 = v[sy] + w.x * (v[sy + sx] - v[sy]);
    const double c01 = v[sz] + w.x * (v[sz + sx] - v[sz]);
    const double c11 = v[sz + sy] + w.x * (v[sz + sy + sx] - v[sz + sy]);
    const double c0 = c00 + w.y * (c10 - c00);
    const double c1 = c01 + w.y * (c11 - c01);
    return c0 + w.z * (c1 - c0);
}

Bounds3 DensityGrid::world_aabb() const {
    Bounds3 b;
    const Bounds3 ib = index_bounds();
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3 p(corner & 1 ? ib.hi.x : ib.lo.x, corner & 2 ? ib.hi.y : ib.lo.y, corner & 4 ? ib.hi.z : ib.lo.z);
        b.expand(transform_point(m_index_to_world, p));
    }
    return b;
}

size_t DensityGrid::memory_bytes() const { return (m_values.size() + m_majorant.size()) * sizeof(float); }

glm::ivec3 DensityGrid::majorant_dims_for(glm::ivec3 dims) {
    return glm::max(glm::ivec3(1), glm::min(glm::ivec3(k_majorant_resolution), dims - 1));
}

uint64_t DensityGrid::estimate_bytes(glm::ivec3 dims) {
    const glm::ivec3 m = majorant_dims_for(dims);
    return (uint64_t(dims.x) * dims.y * dims.z + uint64_t(m.x) * m.y * m.z) * sizeof(float);
}

void DensityGrid::build_majorant() {
    const Vec3 extent = index_bounds().extent();
    m_maj_dims = majorant_dims_for(m_dims);
    for (int a = 0; a < 3; ++a) m_maj_cell[a] = std::max(extent[a], 1.0) / m_maj_dims[a];
    m_majorant.assign(size_t(m_maj_dims.x) * m_maj_dims.y * m_maj_dims.z, 0.0f);
    for (int k = 0; k < m_dims.z; ++k)
        for (int j = 0; j < m_dims.y; ++j)
            for (int i = 0; i < m_dims.x; ++i) {
                const float v = voxel(i, j, k);
                if (v == 0.0f) continue;
                // Voxel (i,j,k) influences the open index range (i-1, i+1) per axis.
                glm::ivec3 lo, hi;
                const glm::ivec3 ijk(i, j, k);
                for (int a = 0; a < 3; ++a) {
                    lo[a] = std::clamp(int(std::floor((ijk[a] - 1) / m_maj_cell[a])), 0, m_maj_dims[a] - 1);
                    hi[a] = std::clamp(int(std::floor((ijk[a] + 1) / m_maj_cell[a])), 0, m_maj_dims[a] - 1);
                }
                for (int z = lo.z; z <= hi.z; ++z)
                    for (int y = lo.y; y <= hi.y; ++y)
                        for (int x = lo.x; x <= hi.x; ++x) {
                            float& m = m_majorant[(size_t(z) * m_maj_dims.y + y) * m_maj_dims.x + x];
                            m = std::max(m, v);
                        }
            }
}

}  // namespace pivol
