// The medium segments of a view ray's path, in order, each with the view's transmittance from
// the ray's origin to the segment's start: the loop of every view leg that adds light where the
// ray enters a segment (the diffusion BSSRDF's exitance, pi-wkb's multiple scattering), which
// stops once that transmittance is below 1e-300.
#pragma once
#include "accel/scene_accel.h"
#include "core/media/transmittance.h"

namespace pivol {

// visit(i, segment, T_view) for each segment of `path` along `ray`.
template <typename Visit>
void for_each_view_segment(const Scene& scene, const Ray& ray, const RayPath& path, const Visit& visit) {
    RGB T_view(1.0);
    for (size_t i = 0; i < path.segments.size(); ++i) {
        const MediumSegment& seg = path.segments[i];
        visit(i, seg, T_view);
        T_view *= exp_neg(optical_depth(scene.media[scene.regions[seg.region].medium], ray, seg.t0, seg.t1));
        if (T_view.max() < 1e-300) break;
    }
}

}  // namespace pivol
