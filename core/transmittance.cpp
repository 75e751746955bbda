// Segment transmittance estimators.
#include "core/transmittance.h"

#include <cmath>

namespace pivol {

namespace {
// The part of [t0, t1] where the grid's density can be non-zero, in index space.
bool clip_to_grid(const GridMedium& g, const Ray& ray, double& t0, double& t1, Vec3& o_idx, Vec3& d_idx) {
    o_idx = transform_point(g.density->world_to_index(), ray.origin);
    d_idx = transform_vector(g.density->world_to_index(), ray.dir);
    double b0, b1;
    if (!g.density->index_bounds().intersect(o_idx, d_idx, b0, b1)) return false;
    t0 = std::max(t0, b0);
    t1 = std::min(t1, b1);
    return t0 < t1;
}
}  // namespace

RGB optical_depth(const Medium& medium, const Ray& ray, double t0, double t1) {
    if (!(t1 > t0)) return RGB(0.0);
    if (const auto* h = medium.homogeneous()) return h->sigma.sigma_t() * (t1 - t0);
    const GridMedium& g = *medium.grid();
    Vec3 o, d;
    if (!clip_to_grid(g, ray, t0, t1, o, d)) return RGB(0.0);
    const double half_voxel_t = 0.5 / std::max(max_abs_component(d), 1e-300);
    const int steps = std::max(1, int(std::min(1e7, std::ceil((t1 - t0) / half_voxel_t))));
    const double h = (t1 - t0) / steps;
    // Composite Simpson: ends weighted 1, midpoints 4, interior ends 2.
    double sum = g.density->lookup_index(o + t0 * d) + g.density->lookup_index(o + t1 * d);
    for (int i = 0; i < steps; ++i) {
        const double ta = t0 + i * h;
        sum += 4.0 * g.density->lookup_index(o + (ta + 0.5 * h) * d);
        if (i > 0) sum += 2.0 * g.density->lookup_index(o + ta * d);
    }
    const double density_integral = std::max(0.0, sum * h / 6.0);
    return g.sigma_per_density.sigma_t() * density_integral;
}

RGB ratio_tracking_transmittance(const Medium& medium, const Ray& ray, double t0, double t1, SampleStream& stream) {
    if (!(t1 > t0)) return RGB(1.0);
    if (const auto* h = medium.homogeneous()) return exp_neg(h->sigma.sigma_t() * (t1 - t0));
    const GridMedium& g = *medium.grid();
    Vec3 o, d;
    if (!clip_to_grid(g, ray, t0, t1, o, d)) return RGB(1.0);
    const RGB sigma_t_unit = g.sigma_per_density.sigma_t();
    const double sigma_unit_max = sigma_t_unit.max();
    RGB tr(1.0);
    walk_majorant_cells(*g.density, o, d, t0, t1, [&](double ta, double tb, double maj_density) {
        const double sigma_maj = maj_density * sigma_unit_max;
        if (sigma_maj <= 0.0) return true;  // empty cell: nothing to track
        double t = ta;
        while (true) {
            t -= std::log1p(-stream.next()) / sigma_maj;
            if (t >= tb) return true;
            const double density = g.density->lookup_index(o + t * d);
            tr *= RGB(1.0) - sigma_t_unit * (density / (sigma_maj));
            // Little light left: Russian roulette (unbiased) ends most of these walks early,
            // as pbrt-v4's shadow rays do.
            if (tr.max() < 0.05) {
                if (stream.next() < 0.75) {
                    tr = RGB(0.0);
                    return false;
                }
                tr *= 4.0;
            }
        }
    });
    return tr;
}

RGB segment_transmittance(const Medium& medium, const Ray& ray, double t0, double t1, TransmittanceMethod method,
                          SampleStream& stream) {
    if (method == TransmittanceMethod::ratio_tracking) return ratio_tracking_transmittance(medium, ray, t0, t1, stream);
    return exp_neg(optical_depth(medium, ray, t0, t1));
}

}  // namespace pivol
