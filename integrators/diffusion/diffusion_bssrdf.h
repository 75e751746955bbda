// The multiple scattering that leaves a translucent object's surface, by diffusion (docs/physics.md
// section 7): what `diffusion` adds to single scattering, and what `pi-wkb` uses instead of its
// path integral where a medium diffuses (ms = diffusion or auto). Two models (parameter
// diffusion_model):
//
//   beam (default): the photon beam diffusion BSSRDF of a half-space, below;
//   grid:           a diffusion solve over the object's whole volume (grid_diffusion.h), for
//                   finite, thin and non-convex objects and oblique light.
//
// The beam model:
//   L_msc(x_o) = (1/pi) integral over the object's surface of R(|x_o - x_i|) E(x_i) dA(x_i):
//                the multiply scattered light leaving the surface point x_o where the view
//                ray enters a homogeneous medium, from the irradiance E at every surface point
//                x_i, with R the photon beam diffusion profile (diffusion_profile.h).
//                Index-matched boundaries: exitance leaves as Lambertian radiance M / pi.
// Behind a smooth dielectric boundary (the region's shape's material; diffusion_boundary.h) the
// separable BSSRDF of Jensen et al. 2001 (their diffusion term (1/pi) F_t R_d F_t) in pbrt-v4's
// normalised form (SeparableBSSRDF: Sp from the profile, Sw = (1 - F) / (c pi),
// NormalizedFresnelBxDF):
//   E(x_i)  is the irradiance transmitted in, each direction's times 1 - F(cos theta_i);
//   R(r)    is the profile with the boundary's A(eta) and exitance weights;
//   L_msc   = M (1 - F(cos theta_o)) / (c pi), c = 1 - 2 C1(exterior), the radiance outside
//           towards w_o, before the view ray's own reflection at x_o: the lobe integrates to 1
//           against the cosine, so the exitance M leaves whole (energy conserved).
//
// The surface integral is estimated with probe rays, as pbrt-v4's BSSRDF sampling (Christensen
// and King's method; King, Kulla, Conty, Fajardo 2013, "BSSRDF Importance Sampling"): a radius r
// from one channel's profile, an axis (the normal with probability 1/2, each tangent 1/4), a
// probe of half-length sqrt(r_max^2 - r^2) along the axis through the point at distance r,
// one of its crossings with the object's surface chosen uniformly; the density of that point
// sums all three axes and channels (one-sample MIS). E(x_i) is the delta lights' irradiance
// through shadow rays (whatever lies between, the object itself included) plus the environment's,
// by one cosine-sampled direction.
//
// A textured medium (core/media/medium.h) gets the beam model with either setting (a grid solve
// holds one albedo): its profile at x_o is that of the albedo there (albedo_profiles.h), as a
// random walk takes the albedo of the point where the view ray enters.
#pragma once
#include <memory>
#include <vector>

#include "core/media/transmittance.h"
#include "integrators/diffusion/albedo_profiles.h"
#include "integrators/diffusion/grid_diffusion.h"
#include "integrators/interface/parameters.h"
#include "integrators/interface/prepare_context.h"

namespace pivol {

class DiffusionBssrdf {
public:
    explicit DiffusionBssrdf(Parameters& params);  // declares diffusion_model, probe_samples, grid_resolution

    // Builds the profiles (or grids) of the media in `wanted` (by medium index; empty: all) that
    // it can serve: uniform, scattering media. Shadow rays use `shadow_method`.
    void prepare(const PrepareContext& context, TransmittanceMethod shadow_method,
                 const std::vector<bool>& wanted = {});
    // Whether this segment starts where the view ray enters a diffusing medium through its own
    // shape: the surface point diffusion needs (a segment may also start at the camera inside,
    // or where a nested region ends).
    bool serves(const MediumSegment& seg) const;
    // Whether it has a model for the medium inside this region's shape.
    bool serves_region(int region) const;
    // The region behind the surface that `path` ends on, where it has a model for it; else -1.
    int served_region_behind(const RayPath& path) const;
    // L_msc leaving surface point x_o (outward normal n_o) of `region` in direction w_o, outside
    // the region's boundary; `albedo` is a textured medium's there (entry_albedo).
    RGB radiance(const Vec3& x_o, const Vec3& n_o, const Vec3& w_o, int region, const std::optional<RGB>& albedo,
                 SampleStream& stream, Scratch& scratch) const;
    // The same at the dielectric surface that `path` ends on, seen along `ray` from outside.
    RGB radiance_behind(const Ray& ray, const RayPath& path, int region, SampleStream& stream, Scratch& scratch) const;
    // The same where `ray` enters segment `seg` of its path, seen along the ray: zero where the
    // segment is not one it serves, or where a refracted ray entered it (its exitance was
    // added at the interface).
    RGB entry_radiance(const Ray& ray, const MediumSegment& seg, SampleStream& stream, Scratch& scratch) const;

private:
    RGB irradiance(const Vec3& p, const Vec3& n, const DiffusionBoundary& boundary, SampleStream& stream,
                   Scratch& scratch) const;
    RGB beam_radiance(const Vec3& x_o, const Vec3& n_o, int region, const std::optional<RGB>& albedo,
                      SampleStream& stream, Scratch& scratch) const;
    void prepare_profiles(const PrepareContext& context, const std::vector<bool>& wanted);
    void prepare_grids(const PrepareContext& context, const std::vector<bool>& wanted);

    bool m_grid_model;
    int m_probe_samples;
    GridDiffusionSettings m_grid_settings;
    TransmittanceMethod m_shadow_method = TransmittanceMethod::quadrature;
    const Scene* m_scene = nullptr;
    const SceneAccel* m_accel = nullptr;
    std::vector<DiffusionBoundary> m_boundaries;              // per region
    std::vector<std::unique_ptr<AlbedoProfiles>> m_profiles;  // beam model: one per medium and boundary
    std::vector<int> m_profile_of_region;                     // into m_profiles; -1: not by the beam model
    std::vector<std::unique_ptr<GridDiffusion>> m_grids;      // grid model: per region; null: not by a grid
};

}  // namespace pivol
