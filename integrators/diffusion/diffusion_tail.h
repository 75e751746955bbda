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
//   L_tail(x, w_out) = sum_i [ E_i p(-w_i, w_out) + (E'_i - E_i) p_i(-w_i, w_out) ]   reduced light
//                    + (phi(x) - 3 g D grad phi(x) . w_out) / (4 pi)                  diffusion's P1
//
// E'_i the reduced irradiance from direction w_i (attenuated by sigma'_t inside, so it holds the
// forward-scattered light as well), E_i = E'_i e^{-g sigma_s t} the part of it that arrives truly
// unscattered over the length t inside, scattered by the phase function p; the rest has been
// scattered forward and arrives spread, scattered by p_i = HG(g g_MS(sigma_s t)), the one lobe
// with the mean cosine of p convolved with the Poisson mixture of its own self-convolutions
// (docs/physics.md 1.5, 7.4). phi is the fluence of a solve whose source is sigma'_s E'
// (DiffusionSource::scattered), J = -D grad phi its flux, and the P1 radiance
// (phi + 3 J . w)/(4 pi) convolved with the phase function, whose first moment is g. The
// albedo at x is in the caller's throughput, as for next-event estimation.
//
// Orders 1..K are then exact (the walk's next-event estimation), and diffusion serves only the
// light that scatters more than K times, seen from a vertex K scatterings into the object and
// at least two transport mean free paths (1 / sigma'_t of its most penetrating channel) inside
// its surface (parameter mc_depth): a walk that stays nearer goes on, whatever its K. Near the
// surface the similarity relation's field of a forward-scattering medium is too dark (a skin
// half-space lit and seen along its normal, dark at K = 4 and 16 with the walks ended anywhere,
// right at K = 4 ended two transport mean free paths deep: BENCHMARKS.md, "mc-diffusion: volpath
// ending in diffusion (issue 11)" and "mc-diffusion: walks hand over only two transport mean
// free paths deep (issue 11)"; docs/physics.md 7.4), as Wang & Jacques's own hybrid hands over
// only below a depth. The exit through the boundary, the low orders that make a
// forward-scattered rim, and a low albedo's few scatterings are all Monte Carlo. K = 0 stops at
// the first vertex on the camera ray; as K grows the estimate tends to `volpath`'s, at the cost
// of longer, noisier paths. By default K follows the object's reduced optical size as
// `hybrid`'s choice does (ms_regime.h): 4 in thick objects, in thin ones the scatterings after
// which a direction's memory g^K has fallen to 5 % (29 for g = 0.9), where diffusion holds only
// for light that has forgotten its direction (docs/physics.md 7.4).
#pragma once
#include <memory>
#include <vector>

#include "integrators/diffusion/grid_diffusion.h"
#include "integrators/diffusion/reduced_light.h"
#include "integrators/interface/parameters.h"
#include "integrators/walk/walk_end.h"

namespace pivol {

class DiffusionTail : public WalkEnd {
public:
    explicit DiffusionTail(Parameters& params);  // declares mc_orders and grid_resolution

    // One solve per diffusing region (grid_diffusion_serves).
    void prepare(const PrepareContext& context);
    // A walk ends where the region has a solve, the walk has made its K scattering vertices, and
    // the vertex lies at least the handover depth inside the object.
    bool ends_walk(int region, int vertices, FunctionRef<bool(double depth)> deeper_than) const override {
        return m_grids[region] != nullptr && vertices >= m_orders_of_region[region] &&
               deeper_than(m_handover_depth[region]);
    }
    // The smallest K of any region (volume_walk.h's light segments rely on it where the tail's
    // unscattered light is not next-event estimation's).
    int fewest_orders() const override { return m_fewest_orders; }
    // L_tail above at vertex x of `region`, each delta light's truly unscattered part E_i p times
    // unscattered_weight(i): it is what next-event estimation would have taken at x, so the
    // walk's light segments weigh it as they weigh that (volume_walk.h).
    RGB in_scattered(const Vec3& x, const Vec3& w_out, int region, SampleStream& stream, Scratch& scratch,
                     FunctionRef<double(int light)> unscattered_weight) const override;

private:
    static RGB scattered_arrival(const RGB& E, const Vec3& to_light, double inside_length, const Vec3& w_out,
                                 const Medium& medium, double unscattered_weight);

    int m_orders;             // -1: from each medium's g
    double m_depth_in_paths;  // the handover depth in transport mean free paths
    GridDiffusionSettings m_grid_settings;
    std::vector<int> m_orders_of_region;
    int m_fewest_orders = 0;
    std::vector<double> m_handover_depth;  // per region, in scene units
    const Scene* m_scene = nullptr;
    std::vector<std::unique_ptr<GridDiffusion>> m_grids;  // per region; null: the walk goes on
    std::vector<std::unique_ptr<ReducedLight>> m_light;   // per region, beside its grid
};

}  // namespace pivol
