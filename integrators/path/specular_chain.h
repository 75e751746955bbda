// Rays through smooth dielectric interfaces (core/scene/dielectric.h), for every integrator.
// At each interface a ray reflects with the unpolarised Fresnel probability F (total internal
// reflection included) and refracts otherwise, so the Fresnel factor over its probability is 1
// (Pharr, Jakob & Humphreys, PBRT 4th ed., sec. 9.5 and 13.1): an unbiased estimate of the
// whole tree of specular branches, one branch per sample.
//
// - cross_interface: one such choice, with the radiance factor of refraction (Veach 1997,
//   sec. 5.2: radiance over n^2 is conserved); at a rough interface one direction sampled from
//   its microfacet BSDF. volpath's paths cross interfaces with it.
// - follow_to_environment: a ray from a point, through any chain of interfaces, to where it
//   leaves the scene: the environment seen along a sampled direction from inside a dielectric.
// - trace_through_dielectrics: a camera ray's chain of straight legs, each handed to the
//   integrator that gathers light along it (direct, mc-raymarch, pi-wkb, diffusion).
// At a rough interface the chain also takes each delta light's reflection or transmission there
// (rough_interface.h): the highlight a rough surface shows, which its sampled branch cannot find.
// After its first leg a chain goes on by Russian roulette on each leg's transmittance, and it
// ends after k_max_interface_crossings (a ray trapped by total internal reflection in clear
// glass); the light it would still have found is lost, which no shipped scene comes near.
#pragma once
#include "accel/scene_transmittance.h"
#include "core/base/function_ref.h"

namespace pivol {

constexpr int k_max_interface_crossings = 64;

// Whether the ray in `path` ends on a dielectric surface.
inline bool ends_on_dielectric(const Scene& scene, const RayPath& path) {
    return path.surface_shape >= 0 && scene.shapes[path.surface_shape].dielectric();
}

// Whether the segment starts where a refracted ray entered its region's shape (a mark the
// chain below sets): the diffusion exitance there was added at the interface.
inline bool entered_by_refraction(const Scene& scene, const MediumSegment& seg) {
    return seg.entry_shape >= 0 && scene.shapes[seg.entry_shape].dielectric();
}

// The next ray of `ray`, whose traced path ends on a dielectric. Smooth: reflected or refracted
// by the Fresnel probability (one number of the stream); a refraction multiplies beta by the
// radiance factor (n_here / n_beyond)^2; pdf 0 (a delta choice). Rough: a direction sampled from
// the microfacet BSDF (core/scene/rough_dielectric.h), beta times f |cos| / pdf (the radiance
// factor included; 0 where the sample fails, and then no ray to trace), and that pdf, for multiple
// importance sampling.
struct InterfaceCrossing {
    Ray ray;
    double pdf;
};
InterfaceCrossing cross_interface(const Scene& scene, const Ray& ray, const RayPath& path, RGB& beta,
                                  SampleStream& stream);

struct EnvironmentPath {
    RGB throughput;          // transmittance times the radiance factors; 0 where an opaque surface blocks it
    Vec3 dir;                // the direction the environment is seen in, after the last interface
    bool crossed_interface;  // whether it met one (then no light-sampling technique could find it)
};
EnvironmentPath follow_to_environment(const Scene& scene, const SceneAccel& accel, const Ray& ray,
                                      TransmittanceMethod method, SampleStream& stream, Scratch& scratch);

// One straight leg of a camera ray's chain: `path` holds what it crosses up to its first
// opaque or dielectric surface. Where the leg starts by refraction into a shape's region, its
// first segment carries that shape as its entry (MediumSegment::entry_shape), as if the ray had
// entered there through an index-matched boundary.
struct ViewLeg {
    RGB radiance;       // gathered along the leg, plus what it sees at its end unless that is a dielectric
    RGB transmittance;  // from the leg's start to its end
};
using LegEstimator = FunctionRef<ViewLeg(const Ray& ray, const RayPath& path, SampleStream& stream, Scratch& scratch)>;
// Radiance leaving a dielectric surface that the camera ray meets from outside, other than
// along the specular branches (the diffusion BSSRDF's exitance); added before the branch is
// chosen.
using InterfaceEstimator =
    FunctionRef<RGB(const Ray& ray, const RayPath& path, SampleStream& stream, Scratch& scratch)>;
inline constexpr auto k_no_interface_radiance = [](const Ray&, const RayPath&, SampleStream&, Scratch&) {
    return RGB(0.0);
};

// The radiance along a camera ray.
RGB trace_through_dielectrics(const Scene& scene, const SceneAccel& accel, const Ray& ray, SampleStream& stream,
                              Scratch& scratch, LegEstimator leg,
                              InterfaceEstimator at_interface = k_no_interface_radiance);

}  // namespace pivol
