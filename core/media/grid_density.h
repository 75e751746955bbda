// The density field of a grid medium: a sparse voxel grid (core/media/density_grid.h) read from
// an OpenVDB file or baked from noise (core/media/grid_sources.h), with trilinear lookup and the
// grid's bricks as majorant cells (runs of equal majorant merged into one tracking segment).
#pragma once
#include <memory>

#include "core/media/density_field.h"
#include "core/media/density_grid.h"

namespace pivol {

class GridDensity final : public DensityField {
public:
    // `source` says where the voxels came from ("vdb FILE:GRID", "noise (baked N^3)") and
    // `load_seconds` how long that took, for the render's build log.
    GridDensity(std::shared_ptr<const DensityGrid> grid, std::string source, double load_seconds);

    std::string kind() const override { return "grid"; }
    double at(const Vec3& p) const override { return m_grid->lookup_world(p); }
    double max_value() const override { return m_grid->max_value(); }
    bool uniform() const override { return false; }
    double integral(const Ray& ray, double t0, double t1) const override;
    void for_each_majorant(const Ray& ray, double t0, double t1, MajorantVisitor visit) const override;
    std::optional<Bounds3> own_bounds() const override { return m_grid->world_aabb(); }
    bool own_bounds_interval(const Ray& ray, double& t0, double& t1) const override;
    double feature_size() const override;
    double cell_length_along(const Vec3& dir) const override;
    int detail_resolution() const override;
    void record_build(BuildLog& log) const override;

private:
    std::shared_ptr<const DensityGrid> m_grid;
    std::string m_source;
    double m_load_seconds;
};

}  // namespace pivol
