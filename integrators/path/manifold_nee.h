// Manifold next-event estimation through one refractive interface (Hanika, Droske & Fascione,
// "Manifold Next Event Estimation", EGSR 2015): a delta light seen from a point x inside a
// dielectric reaches x along one refracted path x -> y -> light, y on the interface. The
// shadow ray of ordinary NEE cannot find it (a delta light behind a delta BSDF has measure 0);
// Newton iterations move y until the refracted ray meets the light, and the generalised
// geometry term turns the light's power into the irradiance at x (docs/physics.md section 12).
//
// - Unknowns: the direction d at x (two coordinates in the plane perpendicular to it), not
//   the point y: the ray x + t d meets the interface at exactly one first point, so the
//   surface is walked by re-tracing (flat mesh faces included: a step may land on a
//   neighbouring face), and the Jacobian of the map d -> (refracted ray) is both Newton's
//   matrix and the geometry term. Constraint: the refracted direction equals the directional
//   light's (2 angles) or the refracted ray passes through the point light (2 lengths,
//   perpendicular to the ray): the angle-difference form of the constraint (Zeltner, Georgiev
//   & Jakob 2020, "Specular Manifold Sampling"), which has the same roots as Hanika et al.'s
//   half-vector form (Snell's law) and a Jacobian that is the geometry term's.
// - One solution from one seed, the straight line towards the light (restarted from a
//   flat-face fixed point where Newton stalls): where several refracted paths reach x (near
//   the back of a sphere, behind the caustic), the others are missed, and near the critical
//   angle Newton can still fail. Biased there (measured for a glass sphere: BENCHMARKS.md,
//   "mc-diffusion: walks hand over only two transport mean free paths deep (issue 11)", its
//   paragraph on glass; docs/physics.md section 12), as the classical MNEE is.
// - Derivatives by ray differentials (Igehy 1999, "Tracing Ray Differentials": transfer and
//   refraction), with the interface's normal curvature: 1/R on a sphere, 0 on
//   a flat face (the face's edges are not differentiable; a solution is accepted only where
//   it converged).
#pragma once
#include <optional>

#include "accel/scene_transmittance.h"
#include "core/base/function_ref.h"

namespace pivol {

// Where a ray from inside a dielectric first meets its boundary.
struct InterfaceHit {
    double t;
    Vec3 normal;       // unit, outward
    double curvature;  // of the boundary there, the same in every direction: 1/R or 0
};
using InterfaceTracer = FunctionRef<std::optional<InterfaceHit>(const Ray&)>;

// A refracted path from x through the interface to a light.
struct RefractedPath {
    Vec3 dir;             // at x, towards the interface point
    InterfaceHit hit;     // x + hit.t * dir
    Vec3 out_dir;         // leaving the interface, towards the light
    double out_distance;  // from the interface to the light; infinite for a directional one
    // Irradiance at x (perpendicular to dir, in the medium of index ior) per unit of the
    // light's irradiance (directional) or intensity (point), before any medium: Fresnel
    // transmittance times the generalised geometry term (docs/physics.md).
    double irradiance_factor;
};

// The refracted path from x (inside, index ior; outside index 1) to the light, found by
// Newton iterations from the direction `seed`; none when they do not converge (or the path
// would need total internal reflection).
std::optional<RefractedPath> solve_refracted_path(const Vec3& x, const Vec3& seed, const Light& light, double ior,
                                                  InterfaceTracer trace);

// A delta light's arrival at a point of the scene through its media, by a straight shadow
// ray, or, where that ray meets a dielectric from inside, by the refracted path through it.
// Blocked (black) by opaque surfaces, by dielectrics met from outside, and by a second
// dielectric boundary on the refracted path.
// Deep inside a dense medium the caller plays the whole arrival by Russian roulette, as any
// shadow ray (volpath's clear balls): the refracted path is no shorter than the straight line.
//
// A rough interface (core/scene/rough_dielectric.h) is crossed by its macro surface's refracted
// path (as_smooth: the integrators that light a dielectric's inside through the view ray's legs,
// an approximation docs/physics.md section 11.1 states), or blocks the light (block: volpath,
// which samples the light at the interface instead, rough_interface.h).
enum class RoughInterfaces { as_smooth, block };

class ManifoldNee {
public:
    ManifoldNee(const Scene& scene, const SceneAccel& accel,
                TransmittanceMethod method = TransmittanceMethod::ratio_tracking,
                RoughInterfaces rough = RoughInterfaces::as_smooth)
        : m_scene(scene), m_accel(accel), m_method(method), m_rough(rough) {}
    // to_light: the direction at x along which the light arrives; irradiance includes the
    // media's transmittance (by `method`).
    LightArrival arrival(const Vec3& x, const Light& light, SampleStream& stream, Scratch& scratch) const;

private:
    LightArrival refracted_arrival(const Vec3& x, const Vec3& seed, int shape, const Light& light, SampleStream& stream,
                                   Scratch& scratch) const;

    const Scene& m_scene;
    const SceneAccel& m_accel;
    TransmittanceMethod m_method;
    RoughInterfaces m_rough;
};

}  // namespace pivol
