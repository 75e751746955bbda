// Whole-scene optical depth and transmittance.
#include "accel/scene_transmittance.h"

namespace pivol {

RGB scene_optical_depth(const Scene& scene, const SceneAccel& accel, const Ray& ray, double t_max, Scratch& scratch) {
    const auto lease = scratch.take<RayPath>();
    RayPath& path = *lease;
    accel.trace(ray, t_max, path);
    return path_optical_depth(scene, ray, path);
}

RGB path_optical_depth(const Scene& scene, const Ray& ray, const RayPath& path) {
    if (path.surface_shape >= 0) return RGB(k_infinity);
    RGB tau;
    for (const MediumSegment& s : path.segments)
        tau += optical_depth(scene.media[scene.regions[s.region].medium], ray, s.t0, s.t1);
    return tau;
}

RGB scene_transmittance(const Scene& scene, const SceneAccel& accel, const Ray& ray, double t_max,
                        TransmittanceMethod method, SampleStream& stream, Scratch& scratch) {
    const auto lease = scratch.take<RayPath>();
    RayPath& path = *lease;
    accel.trace(ray, t_max, path);
    if (path.surface_shape >= 0) return RGB(0.0);
    return path_transmittance(scene, ray, path, method, stream);
}

RGB path_transmittance(const Scene& scene, const Ray& ray, const RayPath& path, TransmittanceMethod method,
                       SampleStream& stream) {
    RGB tr(1.0);
    for (const MediumSegment& s : path.segments) {
        tr *= segment_transmittance(scene.media[scene.regions[s.region].medium], ray, s.t0, s.t1, method, stream);
        if (tr.is_black()) break;
    }
    return tr;
}

}  // namespace pivol
