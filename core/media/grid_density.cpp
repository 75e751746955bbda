// Grid density field: exact integrals and majorant walks in the grid's index space.
#include "core/media/grid_density.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pivol {

namespace {
// The density integral along o + t d (index space) over [t0, t1] (a run of non-empty bricks),
// exactly: trilinear interpolation is a cubic in t inside each cell, so Simpson's rule on every
// piece between two cell faces (found by a 3-D DDA) is exact. Exact also means monotone in t1, as an optical depth
// must be (a fixed-step rule is not: its error changes with the step).
double integrate_density(const DensityGrid& grid, const Vec3& o, const Vec3& d, double t0, double t1) {
    double t_next[3], t_step[3];
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) {
            t_next[a] = t_step[a] = k_infinity;
            continue;
        }
        const double x = o[a] + t0 * d[a];
        const double face = d[a] > 0.0 ? std::floor(x) + 1.0 : std::ceil(x) - 1.0;
        t_next[a] = (face - o[a]) / d[a];
        t_step[a] = 1.0 / std::abs(d[a]);
    }
    double sum = 0.0, ta = t0, fa = grid.lookup_index(o + t0 * d);
    const glm::ivec3 dims = grid.dims();
    for (int pieces = 0; ta < t1 && pieces <= 3 * (dims.x + dims.y + dims.z) + 3; ++pieces) {
        const int a = t_next[0] < t_next[1] ? (t_next[0] < t_next[2] ? 0 : 2) : (t_next[1] < t_next[2] ? 1 : 2);
        const double tb = std::min(t_next[a], t1);
        if (tb > ta) {
            const double fb = grid.lookup_index(o + tb * d);
            sum += (tb - ta) / 6.0 * (fa + 4.0 * grid.lookup_index(o + (0.5 * (ta + tb)) * d) + fb);
            fa = fb;
            ta = tb;
        }
        if (tb == t_next[a]) t_next[a] += t_step[a];
    }
    return sum;
}
}  // namespace

GridDensity::GridDensity(std::shared_ptr<const DensityGrid> grid, std::string source, double load_seconds)
    : m_grid(std::move(grid)), m_source(std::move(source)), m_load_seconds(load_seconds) {}

double GridDensity::integral(const Ray& ray, double t0, double t1) const {
    const Vec3 o = transform_point(m_grid->world_to_index(), ray.origin);
    const Vec3 d = transform_vector(m_grid->world_to_index(), ray.dir);
    double sum = 0.0;  // only where the density can be non-zero: the stored bricks
    walk_majorant_cells(*m_grid, o, d, t0, t1, [&](double ta, double tb, double maj) {
        if (maj > 0.0) sum += integrate_density(*m_grid, o, d, ta, tb);
        return true;
    });
    return std::max(0.0, sum);
}

void GridDensity::for_each_majorant(const Ray& ray, double t0, double t1, MajorantVisitor visit) const {
    const DensityGrid& grid = *m_grid;
    const Vec3 o = transform_point(grid.world_to_index(), ray.origin);
    const Vec3 d = transform_vector(grid.world_to_index(), ray.dir);
    auto density = [&](double t) { return grid.lookup_index(o + t * d); };
    walk_majorant_cells(grid, o, d, t0, t1, [&](double ta, double tb, double maj) {
        return visit({ta, tb, maj, false}, density);
    });
}

bool GridDensity::own_bounds_interval(const Ray& ray, double& t0, double& t1) const {
    const Vec3 o = transform_point(m_grid->world_to_index(), ray.origin),
               d = transform_vector(m_grid->world_to_index(), ray.dir);
    return m_grid->index_bounds().intersect(o, d, t0, t1);
}

double GridDensity::feature_size() const {
    const Mat4& m = m_grid->index_to_world();
    return std::min({glm::length(Vec3(m[0])), glm::length(Vec3(m[1])), glm::length(Vec3(m[2]))});
}

double GridDensity::cell_length_along(const Vec3& dir) const {
    const Vec3 d = transform_vector(m_grid->world_to_index(), dir);
    return 1.0 / std::max(max_abs_component(d), 1e-300);
}

int GridDensity::detail_resolution() const {
    const glm::ivec3 d = m_grid->dims();
    return std::max({d.x, d.y, d.z});
}

void GridDensity::record_build(BuildLog& log) const {
    const glm::ivec3 d = m_grid->dims(), b = m_grid->majorant_dims();
    const double box_bricks = double(b.x) * b.y * b.z;
    char filled[32];
    std::snprintf(filled, sizeof filled, "%.2f %%", 100.0 * double(m_grid->stored_bricks()) / box_bricks);
    log.add("grid",
            m_source + ", " + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z) + ", " +
                std::to_string(m_grid->stored_bricks()) + " bricks stored (" + filled + " of its box)",
            m_load_seconds, m_grid->memory_bytes());
}

}  // namespace pivol
