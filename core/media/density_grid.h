// A read-only scalar density grid stored sparsely as a brick map, with trilinear lookup and
// one majorant per brick. Voxel (i,j,k) holds the value at index-space point (i,j,k) (OpenVDB's
// convention: integer index coordinates are voxel centres); the outermost layer of voxels is
// zero, so the trilinear density falls to zero inside the grid's index bounds and is zero
// everywhere outside them.
//
// Storage (docs/sparse-grids.md): the index box is cut into bricks of 8^3 trilinear cells (an
// OpenVDB leaf node's size). Only bricks whose density is somewhere non-zero are stored, each
// as the 9^3 voxels at its cells' corners: the one-voxel apron on the upper faces repeats the
// first voxels of the next brick, so one lookup reads one brick. A top-level array over the box
// holds each brick's place; every empty brick points at one shared brick of zeros, so a lookup
// never branches on emptiness. Memory therefore grows with the active voxels plus 4 bytes per
// 8^3 voxels of the box.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/base/function_ref.h"
#include "core/base/math.h"

namespace pivol {

// Receives voxels of a grid being built: the box of indices [lo, hi] (inclusive; lo == hi for
// one voxel, larger for an OpenVDB tile) and their common value.
using VoxelVisitor = FunctionRef<void(const glm::ivec3& lo, const glm::ivec3& hi, float value)>;
// Hands every non-zero voxel to the visitor once, in any order. The grid calls it twice: once
// to find the bricks to allocate (in time proportional to the bricks, not to a tile's voxels),
// once to fill them after check_memory has accepted them.
using VoxelSource = FunctionRef<void(VoxelVisitor)>;

class DensityGrid {
public:
    static constexpr int k_brick_shift = 3;
    static constexpr int k_brick_cells = 1 << k_brick_shift;  // trilinear cells per brick edge
    static constexpr int k_brick_edge = k_brick_cells + 1;    // voxels per brick edge, apron included
    static constexpr int k_brick_voxels = k_brick_edge * k_brick_edge * k_brick_edge;

    // A grid of `dims` voxels whose non-zero voxels `voxels` lists (boxes inside [0, dims)).
    // `what` names the grid in the message check_memory throws, before allocating, when its
    // brick index or its bricks do not fit in memory.
    DensityGrid(glm::ivec3 dims, const Mat4& index_to_world, VoxelSource voxels, const std::string& what);
    // The same from dense values, nx*ny*nz entries, x fastest.
    DensityGrid(glm::ivec3 dims, const std::vector<float>& values, const Mat4& index_to_world);

    double lookup_index(const Vec3& idx) const;  // trilinear; zero outside
    double lookup_world(const Vec3& p) const { return lookup_index(transform_point(m_world_to_index, p)); }

    glm::ivec3 dims() const { return m_dims; }
    float voxel(const glm::ivec3& ijk) const;  // zero outside [0, dims)
    Bounds3 index_bounds() const { return {Vec3(0.0), Vec3(m_dims - 1)}; }
    Bounds3 world_aabb() const;
    const Mat4& world_to_index() const { return m_world_to_index; }
    const Mat4& index_to_world() const { return m_index_to_world; }
    double max_value() const { return m_max_value; }
    size_t memory_bytes() const;
    size_t nonzero_voxels() const { return m_nonzero; }
    size_t stored_bricks() const { return m_brick_max.size() - 1; }  // not counting the shared empty one

    // The majorant cells of delta/ratio tracking are the bricks: cell c covers index range
    // [8c, 8c+8] per axis and bounds the density there by the largest of the brick's voxels,
    // which are all the voxels the trilinear filter reads inside it (0 for an empty brick).
    glm::ivec3 majorant_dims() const { return m_bricks; }
    Vec3 majorant_cell_size() const { return Vec3(k_brick_cells); }
    float majorant(int i, int j, int k) const { return m_brick_max[m_brick_index[brick_slot({i, j, k})]]; }

    // Regions of 8^3 bricks (64^3 voxels) let a majorant walk cross empty space in a few steps.
    static constexpr int k_region_shift = 3;
    static constexpr int k_region_bricks = 1 << k_region_shift;
    bool region_empty(const glm::ivec3& brick) const {
        const glm::ivec3 r = brick >> k_region_shift;
        return m_region_max[(size_t(r.z) * m_regions.y + r.y) * m_regions.x + r.x] == 0.0f;
    }

private:
    size_t brick_slot(const glm::ivec3& b) const { return (size_t(b.z) * m_bricks.y + b.y) * m_bricks.x + b.x; }
    void mark_bricks(VoxelSource voxels, const std::string& what);
    void fill_bricks(VoxelSource voxels);
    void find_region_maxima();

    glm::ivec3 m_dims;
    glm::ivec3 m_bricks;                  // bricks along each axis over the dims-1 cells
    std::vector<uint32_t> m_brick_index;  // per brick of the box: its place in m_voxels (0: empty)
    std::vector<float> m_voxels;          // k_brick_voxels per stored brick, x fastest; brick 0 is zeros
    std::vector<float> m_brick_max;       // per stored brick: its largest voxel
    glm::ivec3 m_regions;                 // regions of bricks along each axis
    std::vector<float> m_region_max;      // per region: its bricks' largest majorant
    Mat4 m_index_to_world, m_world_to_index;
    double m_max_value = 0.0;
    size_t m_nonzero = 0;
};

// Walks the majorant cells that the index-space ray origin + t*dir crosses for t in [t0, t1]
// (3-D DDA, Amanatides & Woo 1987) and calls visit(ta, tb, majorant) once per run of cells with
// equal majorants (so empty space is one segment); visit returns false to stop. In an empty
// region of bricks the DDA advances by the number of brick faces crossed before the region's
// face on each axis at once, so it stays the same walk as brick by brick, only shorter.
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
    double run_start = t0, run_majorant = grid.majorant(c.x, c.y, c.z);
    while (true) {
        if (run_majorant == 0.0 && grid.region_empty(c)) {
            const glm::ivec3 first = (c >> DensityGrid::k_region_shift) << DensityGrid::k_region_shift;
            glm::ivec3 left;  // brick faces to cross along each axis before the region's face
            double t_exit = k_infinity;
            int exit_axis = 0;
            for (int a = 0; a < 3; ++a) {
                left[a] = step[a] > 0 ? first[a] + DensityGrid::k_region_bricks - 1 - c[a] : c[a] - first[a];
                const double t = step[a] != 0 ? t_next[a] + left[a] * t_delta[a] : k_infinity;
                if (t < t_exit) {
                    t_exit = t;
                    exit_axis = a;
                }
            }
            for (int a = 0; a < 3; ++a) {
                const int crossed = a == exit_axis ? left[a] + 1
                                    : t_next[a] <= t_exit
                                        ? std::min(left[a], int((t_exit - t_next[a]) / t_delta[a]) + 1)
                                        : 0;
                c[a] += crossed * step[a];
                t_next[a] += crossed * t_delta[a];
            }
            if (t_exit >= t1 || glm::any(glm::lessThan(c, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(c, n)))
                break;
            const double m = grid.majorant(c.x, c.y, c.z);
            if (m == run_majorant) continue;
            if (!visit(run_start, t_exit, run_majorant)) return;
            run_start = t_exit;
            run_majorant = m;
            continue;
        }
        const int axis = (t_next.x < t_next.y) ? (t_next.x < t_next.z ? 0 : 2) : (t_next.y < t_next.z ? 1 : 2);
        const double t_end = std::min(t1, t_next[axis]);
        c[axis] += step[axis];
        if (t_end >= t1 || c[axis] < 0 || c[axis] >= n[axis]) break;
        t_next[axis] += t_delta[axis];
        const double m = grid.majorant(c.x, c.y, c.z);
        if (m == run_majorant) continue;
        if (!visit(run_start, t_end, run_majorant)) return;
        run_start = t_end;
        run_majorant = m;
    }
    visit(run_start, t1, run_majorant);
}

}  // namespace pivol
