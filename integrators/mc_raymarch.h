// `mc-raymarch`: the paper's comparison method (Premoze et al. 2003, Sec. 5, "Monte Carlo Ray
// Tracing"). The view ray is marched in steps dx; at each step (a jittered point inside it)
// the unscattered contribution of every light (phase function times transmittance, eq. 16)
// is added, and in-scattered light is gathered recursively from M directions:
//
//   L(x, w) = sum_k T(x, x_k) sigma_s(x_k) dx [ sum_i P E_i T_i(x_k)
//                                               + (4 pi / M) sum_j P(w_j) L(x_k, w_j) ]
//             + T(x, x_end) L_background
//
// with the recursion stopped at `depth` (the paper's 4 pi / N there means 4 pi / M; and it
// marches along x - s w, our camera rays' direction). Directions are uniform on the sphere as
// in the paper, or phase-sampled (weight 1/M) with `directions: "phase"`.
// Biased: scattering orders above depth + 1 are missing (darkening, worst at high albedo),
// and in grid media the view transmittance is integrated at the step size. In homogeneous
// media each step's point is uniformly jittered and T is exact, so depth 0 is unbiased single
// scattering. Cost grows as (steps * M)^depth.
//
// Parameters: docs/integrators.md (written from the declarations in the constructor).
#pragma once
#include <optional>

#include "integrators/interface/integrator.h"
#include "integrators/light_cache/light_transmittance.h"
#include "integrators/path/specular_chain.h"

namespace pivol {

class McRaymarchIntegrator : public Integrator {
public:
    explicit McRaymarchIntegrator(Parameters& params);
    std::string name() const override { return "mc-raymarch"; }
    void prepare(const PrepareContext& context) override;
    RGB radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const override {
        return march(ray, m_depth, std::nullopt, stream, scratch);
    }

private:
    // Radiance along a ray through any dielectrics (specular_chain.h), gathering `depth_left`
    // more levels at each step of each straight leg. `albedo` is the one the path took where it
    // last entered a textured medium (core/media/medium.h), until it enters one again.
    RGB march(const Ray& ray, int depth_left, const std::optional<RGB>& albedo, SampleStream& stream,
              Scratch& scratch) const;
    ViewLeg leg(const Ray& ray, const RayPath& path, int depth_left, const std::optional<RGB>& albedo,
                SampleStream& stream, Scratch& scratch) const;
    RGB gather(const Vec3& x, int region, const Vec3& dir, int depth_left, const std::optional<RGB>& albedo,
               SampleStream& stream, Scratch& scratch) const;

    LightTransmittance m_lights;
    double m_dx;
    int m_directions;
    int m_depth;
    bool m_phase_sampling;
    const Scene* m_scene = nullptr;
    const SceneAccel* m_accel = nullptr;
    std::vector<double> m_region_dx;  // the step used in each region
};

}  // namespace pivol
