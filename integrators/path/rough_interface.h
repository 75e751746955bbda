// Light sampling at a rough dielectric interface (core/scene/rough_dielectric.h). A smooth
// interface is a delta vertex, and delta lights reach what lies behind it through manifold
// next-event estimation (manifold_nee.h); a rough one scatters over a lobe, so, as in pbrt-v4's
// volpath, it is a vertex of its own: next-event estimation there replaces manifold NEE. Each
// delta light's light reflected or transmitted by the microfacet BSDF towards where the ray came
// from, through a shadow ray from the light's side of the surface; the environment by its own
// sampling, weighted by the balance heuristic against the BSDF's (whose half is the path's next
// ray, cross_interface's sample, weighted by lobe_sampled_weight with its pdf). A point inside a
// rough dielectric is lit by its delta lights only this way: volpath's shadow rays from inside
// end at the interface (ManifoldNee's rough-interface rule).
#pragma once
#include "accel/scene_transmittance.h"
#include "core/base/function_ref.h"

namespace pivol {

// The local frame of the rough interface that `path` ends on: +z its outward normal, wo the
// direction back along `ray`.
struct RoughInterfaceFrame {
    RoughInterfaceFrame(const Ray& ray, const RayPath& path);
    Vec3 to_world(const Vec3& local) const { return frame.to_world(local); }
    Vec3 to_local(const Vec3& world) const { return frame.to_local(world); }
    Frame frame;
    Vec3 wo;
};

// Every delta light's share, scattered at the rough interface that `path` ends on into -ray.dir,
// each times weight(i) (i its index in Scene::lights: a multiple-importance weight against
// another technique for the same path; 1 where there is none).
RGB rough_interface_delta_lighting(const Scene& scene, const SceneAccel& accel, const Ray& ray, const RayPath& path,
                                   TransmittanceMethod method, SampleStream& stream, Scratch& scratch,
                                   FunctionRef<double(size_t light)> weight);
inline RGB rough_interface_delta_lighting(const Scene& scene, const SceneAccel& accel, const Ray& ray,
                                          const RayPath& path, TransmittanceMethod method, SampleStream& stream,
                                          Scratch& scratch) {
    return rough_interface_delta_lighting(scene, accel, ray, path, method, stream, scratch, [](size_t) { return 1.0; });
}

// The environment-sampling half there (none without an environment).
RGB rough_interface_environment_half(const Scene& scene, const SceneAccel& accel, const Ray& ray, const RayPath& path,
                                     TransmittanceMethod method, SampleStream& stream, Scratch& scratch);

}  // namespace pivol
