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

// The density integral along o + t d (index space) over [t0, t1], exactly: trilinear
// interpolation is a cubic in t inside each cell, so Simpson's rule on every piece between two
// cell faces (found by a 3-D DDA) is exact. Exact also means monotone in t1, as an optical depth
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

RGB optical_depth(const Medium& medium, const Ray& ray, double t0, double t1) {
    if (!(t1 > t0)) return RGB(0.0);
    if (const auto* h = medium.homogeneous()) return h->sigma.sigma_t() * (t1 - t0);
    const GridMedium& g = *medium.grid();
    Vec3 o, d;
    if (!clip_to_grid(g, ray, t0, t1, o, d)) return RGB(0.0);
    const double density_integral = std::max(0.0, integrate_density(*g.density, o, d, t0, t1));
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
