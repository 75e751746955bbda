// Brick-map density grid: building the bricks from a voxel source, and trilinear lookup.
#include "core/media/density_grid.h"

#include <algorithm>
#include <cmath>

#include "core/base/memory_budget.h"
#include "core/base/stats.h"

namespace pivol {

namespace {
constexpr int k_cells = DensityGrid::k_brick_cells;

// The bricks along one axis holding voxels lo..hi: from the brick whose apron (last voxel) is lo,
// when lo starts a brick, to the brick of hi.
void brick_range(int lo, int hi, int bricks, int& first, int& last) {
    first = lo / k_cells - (lo % k_cells == 0 && lo > 0 ? 1 : 0);
    last = std::min(hi / k_cells, bricks - 1);
}

// Calls f(brick) for every brick holding a voxel of the box [lo, hi].
template <typename F>
void for_each_brick_holding(const glm::ivec3& lo, const glm::ivec3& hi, const glm::ivec3& bricks, F&& f) {
    glm::ivec3 first, last;
    for (int a = 0; a < 3; ++a) brick_range(lo[a], hi[a], bricks[a], first[a], last[a]);
    for (int z = first.z; z <= last.z; ++z)
        for (int y = first.y; y <= last.y; ++y)
            for (int x = first.x; x <= last.x; ++x) f(glm::ivec3(x, y, z));
}

size_t local_offset(const glm::ivec3& l) {
    return (size_t(l.z) * DensityGrid::k_brick_edge + l.y) * DensityGrid::k_brick_edge + l.x;
}

std::string brick_count_text(double bricks) {
    return std::to_string(uint64_t(bricks)) + " bricks of " + std::to_string(k_cells) + "^3 voxels";
}
}  // namespace

DensityGrid::DensityGrid(glm::ivec3 dims, const Mat4& index_to_world, VoxelSource voxels, const std::string& what)
    : m_dims(dims),
      m_bricks(glm::max(glm::ivec3(1), (dims - 1 + k_cells - 1) / k_cells)),
      m_index_to_world(index_to_world),
      m_world_to_index(glm::inverse(index_to_world)) {
    mark_bricks(voxels, what);
    fill_bricks(voxels);
    find_region_maxima();
}

DensityGrid::DensityGrid(glm::ivec3 dims, const std::vector<float>& values, const Mat4& index_to_world)
    : DensityGrid(
          dims, index_to_world,
          [&](VoxelVisitor visit) {
              size_t at = 0;
              for (int k = 0; k < dims.z; ++k)
                  for (int j = 0; j < dims.y; ++j)
                      for (int i = 0; i < dims.x; ++i, ++at)
                          if (values[at] != 0.0f) visit({i, j, k}, {i, j, k}, values[at]);
          },
          "a density grid of " + std::to_string(dims.x) + " x " + std::to_string(dims.y) + " x " +
              std::to_string(dims.z) + " voxels") {}

// First pass: which bricks hold a non-zero voxel; they get consecutive places (from 1, after
// the shared empty brick) in slot order, so bricks that are neighbours along x are neighbours
// in memory.
void DensityGrid::mark_bricks(VoxelSource voxels, const std::string& what) {
    // In double: a damaged grid's box may hold more bricks than 64 bits count bytes for.
    const double slots = double(m_bricks.x) * m_bricks.y * m_bricks.z;
    check_memory(what + ": its index of " + brick_count_text(slots) + " over the box",
                 uint64_t(std::min(slots * sizeof(uint32_t), 0x1p62)));
    m_brick_index.assign(size_t(slots), 0);
    voxels([&](const glm::ivec3& lo, const glm::ivec3& hi, float v) {
        if (v != 0.0f)
            for_each_brick_holding(lo, hi, m_bricks, [&](const glm::ivec3& b) { m_brick_index[brick_slot(b)] = 1; });
    });
    const uint64_t stored = 1 + uint64_t(std::count(m_brick_index.begin(), m_brick_index.end(), 1u));
    check_memory(what + ": its " + brick_count_text(double(stored - 1)) + " holding non-zero voxels",
                 stored * (k_brick_voxels + 1) * sizeof(float));
    uint32_t place = 1;
    for (uint32_t& slot : m_brick_index)
        if (slot == 1) slot = place++;
    m_voxels.assign(size_t(stored) * k_brick_voxels, 0.0f);
    m_brick_max.assign(size_t(stored), 0.0f);
}

// Second pass: every voxel into each brick that holds it, then the bricks' maxima.
void DensityGrid::fill_bricks(VoxelSource voxels) {
    voxels([&](const glm::ivec3& lo, const glm::ivec3& hi, float v) {
        if (v == 0.0f) return;
        m_nonzero += size_t(hi.x - lo.x + 1) * (hi.y - lo.y + 1) * (hi.z - lo.z + 1);
        m_max_value = std::max(m_max_value, double(v));
        for_each_brick_holding(lo, hi, m_bricks, [&](const glm::ivec3& b) {
            float* brick = &m_voxels[size_t(m_brick_index[brick_slot(b)]) * k_brick_voxels];
            const glm::ivec3 origin = b * k_cells, from = glm::max(lo, origin), to = glm::min(hi, origin + k_cells);
            for (int z = from.z; z <= to.z; ++z)
                for (int y = from.y; y <= to.y; ++y)
                    for (int x = from.x; x <= to.x; ++x) brick[local_offset(glm::ivec3(x, y, z) - origin)] = v;
        });
    });
    for (size_t brick = 0; brick < m_brick_max.size(); ++brick) {
        const float* v = &m_voxels[brick * k_brick_voxels];
        m_brick_max[brick] = *std::max_element(v, v + k_brick_voxels);
    }
}

void DensityGrid::find_region_maxima() {
    m_regions = (m_bricks + k_region_bricks - 1) >> k_region_shift;
    m_region_max.assign(size_t(m_regions.x) * m_regions.y * m_regions.z, 0.0f);
    size_t slot = 0;
    for (int z = 0; z < m_bricks.z; ++z)
        for (int y = 0; y < m_bricks.y; ++y)
            for (int x = 0; x < m_bricks.x; ++x, ++slot) {
                const glm::ivec3 r = glm::ivec3(x, y, z) >> k_region_shift;
                float& m = m_region_max[(size_t(r.z) * m_regions.y + r.y) * m_regions.x + r.x];
                m = std::max(m, m_brick_max[m_brick_index[slot]]);
            }
}

double DensityGrid::lookup_index(const Vec3& idx) const {
    ++thread_counters().medium_lookups;
    const Vec3 f = glm::floor(idx);
    const glm::ivec3 i0(f);
    if (!(idx.x >= 0.0 && idx.y >= 0.0 && idx.z >= 0.0) || i0.x >= m_dims.x - 1 || i0.y >= m_dims.y - 1 ||
        i0.z >= m_dims.z - 1)
        return 0.0;  // the outer voxels are zero, so the trilinear density is zero out here too
    // i0 >= 0 here, so shifts and masks are the brick and the place in it.
    const uint32_t brick = m_brick_index[brick_slot(i0 >> k_brick_shift)];
    constexpr size_t sx = 1, sy = k_brick_edge, sz = k_brick_edge * k_brick_edge;
    const float* v = &m_voxels[size_t(brick) * k_brick_voxels + local_offset(i0 & (k_cells - 1))];
    const Vec3 w = idx - f;
    const double c00 = v[0] + w.x * (v[sx] - v[0]);
    const double c10 = v[sy] + w.x * (v[sy + sx] - v[sy]);
    const double c01 = v[sz] + w.x * (v[sz + sx] - v[sz]);
    const double c11 = v[sz + sy] + w.x * (v[sz + sy + sx] - v[sz + sy]);
    const double c0 = c00 + w.y * (c10 - c00);
    const double c1 = c01 + w.y * (c11 - c01);
    return c0 + w.z * (c1 - c0);
}

float DensityGrid::voxel(const glm::ivec3& ijk) const {
    if (glm::any(glm::lessThan(ijk, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(ijk, m_dims))) return 0.0f;
    const glm::ivec3 b = glm::min(ijk / k_cells, m_bricks - 1);  // the last voxel may be an apron only
    return m_voxels[size_t(m_brick_index[brick_slot(b)]) * k_brick_voxels + local_offset(ijk - b * k_cells)];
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

size_t DensityGrid::memory_bytes() const {
    return m_brick_index.size() * sizeof(uint32_t) +
           (m_voxels.size() + m_brick_max.size() + m_region_max.size()) * sizeof(float);
}

}  // namespace pivol
