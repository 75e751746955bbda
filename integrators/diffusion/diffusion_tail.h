// Where a Monte Carlo random walk inside a diffusing object hands over to diffusion: the hybrid
// Monte Carlo-diffusion method (Wang & Jacques 1993, "Hybrid model of Monte Carlo simulation
// and diffusion theory for light reflectance by turbid media", JOSA A 10(8)), as the end of a
// volumetric path (the `mc-diffusion` integrator, mc_diffusion.h; docs/physics.md 7.4).
//
// A path from the camera that reaches its (K+1)-th scattering vertex x inside a homogeneous
// object stops there, and instead of sampling on takes the radiance scattered at x towards
// the previous vertex (w_out) of all the light arriving at x, in the similarity relation's
// decomposition (grid_diffusion.h, reduced_light.h):
//
//   L_tail(x, w_out) = sum_arrivals p(-w_i, w_out) E'_i(x)                 the reduced light
//                    + (phi(x) - 3 g D grad phi(x) . w_out) / (4 pi)       diffusion's P1
//
// E'_i the reduced unscattered irradiance from direction w_i (attenuated by sigma'_t inside,
// so it holds the forward-scattered light as well), phi the fluence of a solve whose source is
// sigma'_s E' (DiffusionSource::scattered), J = -D grad phi its flux, and the P1 radiance
// (phi + 3 J . w)/(4 pi) convolved with the phase function, whose first moment is g. The
// albedo at x is in the caller's throughput, as for next-event estimation.
//
// Orders 1..K are then exact (the walk's next-event estimation), and diffusion serves only the
// light that scatters more than K times, seen from a vertex K scatterings into the object
// (where the light has forgotten its direction, unlike at the surface): the exit through the
// boundary, the low orders that make a forward-scattered rim, and a low albedo's few
// scatterings are all Monte Carlo. K = 0 stops at the first vertex on the camera ray; as K grows
// the estimate tends to `volpath`'s, at the cost of longer paths. By default K is the number of
// scatterings after which a direction's memory g^K has fallen to 5 % (the phase function's mean
// cosine g: 14 for g = 0.8, 29 for g = 0.9; at least 4, for isotropic scattering too): the similarity
// relation's diffusion holds for light that has forgotten its direction, and measured on a
// half-space of skin its P1 field is 10-13 % too dark even there, so the tail should carry as
// little as the walk's cost allows (docs/physics.md 7.4).
#pragma once
#include <memory>
#include <vector>

#include "integrators/diffusion/grid_diffusion.h"
#include "integrators/diffusion/reduced_light.h"
#include "integrators/parameters.h"

namespace pivol {

class DiffusionTail {
public:
    explicit DiffusionTail(Parameters& params);  // declares mc_orders and grid_resolution

    // One solve per diffusing region (grid_diffusion_serves).
    void prepare(const PrepareContext& context);
    // Whether a walk whose vertex in `region` is its (vertices + 1)-th ends there: the region
    // has a solve and the walk has made its K scattering vertices.
    bool ends_walk(int region, int vertices) const {
        return m_grids[region] != nullptr && vertices >= m_orders_of_region[region];
    }
    // L_tail above at vertex x of `region`.
    RGB in_scattered(const Vec3& x, const Vec3& w_out, int region, SampleStream& stream) const;

private:
    int m_orders;  // -1: from each medium's g
    GridDiffusionSettings m_grid_settings;
    std::vector<int> m_orders_of_region;
    const Scene* m_scene = nullptr;
    std::vector<std::unique_ptr<GridDiffusion>> m_grids;  // per region; null: the walk goes on
    std::vector<std::unique_ptr<ReducedLight>> m_light;   // per region, beside its grid
};

}  // namespace pivol
