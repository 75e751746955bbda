// A dense, read-only scalar density grid with trilinear lookup and a coarse majorant grid.
// Voxel (i,j,k) holds the value at index-space point (i,j,k); the outermost layer of voxels
// is zero padding, so the trilinear density falls to zero inside the grid's index bounds and
// is zero everywhere outside them.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/base/math.h"

namespace pivol {

class DensityGrid {
public:
    // `values` has nx*ny*nz entries, x fastest; index_to_world maps index space to world space.
    DensityGrid(glm::ivec3 dims, std::vector<float> values, const Mat4& index_to_world);

    // What a grid of `dims` holds (voxels and majorant), for checking before the voxels are
    // allocated; equals memory_bytes() once built.
    static uint64_t estimate_bytes(glm::ivec3 dims);

    double lookup_index(const Vec3& idx) const;  // trilinear; zero outside
    double lookup_world(const Vec3& p) const { return lookup_index(transform_point(m_world_to_index, p)); }

    glm::ivec3 dims() const { return m_dims; }
    float voxel(int i, int j, int k) const { return m_values[(size_t(k) * m_dims.y + j) * m_dims.x + i]; }
    Bounds3 index_bounds() const { return {Vec3(0.0), Vec3(m_dims - 1)}; }
    Bounds3 world_aabb() const;
    const Mat4& world_to_index() const { return m_world_to_index; }
    const Mat4& index_to_world() const { return m_index_to_world; }
    double max_value() const { return m_max_value; }
    size_t memory_bytes() const;
    size_t nonzero_voxels() const { return m_nonzero; }

    // Coarse grid of maxima for delta/ratio tracking: cell c covers index range
    // [c*cell_size, (c+1)*cell_size] per axis and stores the maximum of every voxel that the
    // trilinear filter reads inside it, so majorant >= density everywhere in the cell.
    glm::ivec3 majorant_dims() const { return m_maj_dims; }
    Vec3 majorant_cell_size() const { return m_maj_cell; }
    float majorant(int i, int j, int k) const { return m_majorant[(size_t(k) * m_maj_dims.y + j) * m_maj_dims.x + i]; }

private:
    static constexpr int k_majorant_resolution = 16;  // cells along each axis, at most
    static glm::ivec3 majorant_dims_for(glm::ivec3 dims);
    void build_majorant();

    glm::ivec3 m_dims;
    std::vector<float> m_values;
    Mat4 m_index_to_world, m_world_to_index;
    double m_max_value = 0.0;
    size_t m_nonzero = 0;
    glm::ivec3 m_maj_dims{1};
    Vec3 m_maj_cell{1.0};
    std::vector<float> m_majorant;
};

// Walks the majorant cells that the index-space ray origin + t*dir crosses for t in [t0, t1]
// (3-D DDA, Amanatides & Woo 1987) and calls visit(ta, tb, majorant); visit returns false to stop.
template <typename Visit>
void walk_majorant_cells(const DensityGrid& grid, const Vec3& origin, const Vec3& dir, double t0, double t1,
                         Visit&& visit) {
    const Bounds3 bounds = grid.index_bounds();
    double b0, b1;
    if (!bounds.intersect(origin, dir, b0, b1)) return;
    t0 = std::max(t0, b0);
    t1 = std::min(t1, b1);
    if (!(t0 < t1)) return;
    const glm::ivec3 n = grid.majorant_dims();
    const Vec3 cell = grid.majorant_cell_size();
    const Vec3 p = (origin + t0 * dir) / cell;
    glm::ivec3 c = glm::clamp(glm::ivec3(glm::floor(p)), glm::ivec3(0), n - 1);
    glm::ivec3 step;
    Vec3 t_next, t_delta;
    for (int a = 0; a < 3; ++a) {
        if (dir[a] > 0) {
            step[a] = 1;
            t_next[a] = t0 + ((c[a] + 1) * cell[a] - (origin[a] + t0 * dir[a])) / dir[a];
            t_delta[a] = cell[a] / dir[a];
        } else if (dir[a] < 0) {
            step[a] = -1;
            t_next[a] = t0 + (c[a] * cell[a] - (origin[a] + t0 * dir[a])) / dir[a];
            t_delta[a] = -cell[a] / dir[a];
        } else {
            step[a] = 0;
            t_next[a] = k_infinity;
            t_delta[a] = k_infinity;
        }
    }
    double t = t0;
    while (t < t1) {
        const int axis = (t_next.x < t_next.y) ? (t_next.x < t_next.z ? 0 : 2) : (t_next.y < t_next.z ? 1 : 2);
        const double t_end = std::min(t1, t_next[axis]);
        if (!visit(t, t_end, double(grid.majorant(c.x, c.y, c.z)))) return;
        t = t_end;
        c[axis] += step[axis];
        if (c[axis] < 0 || c[axis] >= n[axis]) return;
        t_next[axis] += t_delta[axis];
    }
}

}  // namespace pivol
