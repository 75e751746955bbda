// Segment transmittance estimators.
#include "core/media/transmittance.h"

#include <cmath>

#include "core/media/tracking.h"

namespace pivol {

RGB optical_depth(const Medium& medium, const Ray& ray, double t0, double t1) {
    if (!(t1 > t0)) return RGB(0.0);
    return medium.unit().sigma_t() * medium.density().integral(ray, t0, t1);
}

RGB ratio_tracking_transmittance(const Medium& medium, const Ray& ray, double t0, double t1, SampleStream& stream) {
    if (!(t1 > t0)) return RGB(1.0);
    const RGB sigma_t_unit = medium.unit().sigma_t();
    const double sigma_unit_max = sigma_t_unit.max();
    RGB tr(1.0);
    medium.density().for_each_majorant(ray, t0, t1, [&](const MajorantSegment& seg, DensityAlongRay density) {
        if (seg.tight) {  // the density is known all along: the exact transmittance
            tr *= exp_neg(sigma_t_unit * (seg.max_density * (seg.t1 - seg.t0)));
            return true;
        }
        // One grey majorant (the largest channel's) serves all three channels.
        const double sigma_maj = seg.max_density * sigma_unit_max;
        return sample_tentative_collisions(seg.t0, seg.t1, sigma_maj, stream, [&](double t, double) {
            tr *= RGB(1.0) - sigma_t_unit * (density(t) / sigma_maj);
            // Little light left: Russian roulette (unbiased) ends most of these walks early,
            // as pbrt-v4's shadow rays do.
            if (tr.max() < 0.05) {
                if (stream.next() < 0.75) {
                    tr = RGB(0.0);
                    return false;
                }
                tr *= 4.0;
            }
            return true;
        });
    });
    return tr;
}

RGB segment_transmittance(const Medium& medium, const Ray& ray, double t0, double t1, TransmittanceMethod method,
                          SampleStream& stream) {
    if (method == TransmittanceMethod::ratio_tracking) return ratio_tracking_transmittance(medium, ray, t0, t1, stream);
    return exp_neg(optical_depth(medium, ray, t0, t1));
}

}  // namespace pivol
