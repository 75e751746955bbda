// The light reaching a point inside a diffusing object unscattered, as the similarity relation
// counts it: inside the object's own medium attenuated by the reduced coefficient
// sigma'_t = sigma_a + (1 - g) sigma_s (the forward part of the phase function counts as
// unscattered: what scatters forward by angles below the phase function's mean cosine travels on
// as if it had not), and by whatever lies outside as shadow rays see it (docs/physics.md 7.2).
// The grid solve's source is sigma'_s times it (grid_diffusion.h); the Monte Carlo walk that
// ends in diffusion scatters it at its last vertex (diffusion_tail.h).
//
// Index-matched, each delta light by a shadow ray and the sky by importance-sampled directions.
// Behind a dielectric boundary (diffusion_boundary.h) each delta light by manifold NEE
// (manifold_nee.h: the refracted path, its Fresnel transmittance and focusing), its inside leg
// re-attenuated by sigma'_t; the sky along uniformly sampled directions inside that refract out
// where they meet the boundary (chosen with probability 1 - F, radiance times eta^2 inside);
// light that reaches the point only after internal reflections is left out (an approximation).
#pragma once
#include "accel/scene_accel.h"
#include "core/base/function_ref.h"
#include "integrators/diffusion/diffusion_boundary.h"

namespace pivol {

// One arrival at the point: irradiance E from direction to_light (a sky direction's radiance
// already divided by its sampling density and count), having crossed `inside_length` of the
// region's own medium on its way; `light` is the delta light's index in Scene::lights, -1 for
// the sky.
using ReducedArrivalVisitor = FunctionRef<void(const RGB& E, const Vec3& to_light, double inside_length, int light)>;

class ReducedLight {
public:
    ReducedLight(const Scene& scene, const SceneAccel& accel, int region);

    // Visits every arrival at p, the sky's along `sky_directions` sampled directions; false
    // (and the visits so far are to be dropped) where p is not inside the region after all.
    bool visit(const Vec3& p, int sky_directions, SampleStream& stream, Scratch& scratch,
               ReducedArrivalVisitor visit) const;
    // The sum of the arrivals' irradiance: the reduced fluence E_ri(p); 0 where p is outside.
    RGB fluence(const Vec3& p, int sky_directions, SampleStream& stream, Scratch& scratch, bool& inside) const;

private:
    bool visit_index_matched(const Vec3& p, int sky_directions, SampleStream& stream, Scratch& scratch,
                             ReducedArrivalVisitor visit) const;
    bool visit_refracted(const Vec3& p, int sky_directions, SampleStream& stream, Scratch& scratch,
                         ReducedArrivalVisitor visit) const;
    RGB environment_inside(const Ray& ray, const RayPath& path, SampleStream& stream, Scratch& scratch) const;

    const Scene& m_scene;
    const SceneAccel& m_accel;
    int m_region, m_shape;
    RGB m_sigma_t_reduced, m_sigma_removed;  // removed: g sigma_s = sigma_t - sigma'_t
    DiffusionBoundary m_boundary;
};

}  // namespace pivol
