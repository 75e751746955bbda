// Where a volume walk (volume_walk.h) continues in the similar, reduced medium: after K exact
// scattering vertices inside a homogeneous forward-scattering object, at a vertex at least
// `similarity_depth` transport mean free paths inside its surface, the walk goes on in the
// delta-Eddington medium of core/media/delta_eddington.h (the `mc-similarity` integrator,
// mc_similarity.h; docs/physics.md 7.5).
//
// At that vertex x (its (K+1)-th or later) the walk scatters once more by the medium's own phase function p,
// and takes every light from there on in the reduced medium M*:
//
//   L_tail(x, w_out) = sum_i E_i T*(x, light i) p(-w_i, w_out) + int p(-w, w_out) L*(x, w) dw,
//
// the first term next-event estimation at x through M* (its transmittance T*, sigma*_t =
// sigma_a + (1 - g^2) sigma_s, holds the light that M scatters within its forward peak, which M*
// counts as unscattered), the second a direction drawn from p at x and a walk in M* from there
// (L* the light M* brings back along it, by volpath's own estimator in the reduced scene). The
// orders 1..K and the scattering at x are exact; the rest is the similarity relation's, which
// holds where the light has forgotten its direction: deeper than about a transport mean free
// path (measured: BENCHMARKS.md, "mc-similarity"). What it buys: M*'s walks take 1 - g^2 as many vertices (0.36
// at g = 0.8, 0.19 at 0.9), and their next-event estimates lose the forward peak of p (g* =
// 0.44 and 0.47), which is where volpath's variance comes from (docs/physics.md 3.1).
//
// The walk's light segments (volume_walk.h) from the vertex before x stand in for part of x's
// next-event estimate, the balance heuristic's share 1 - w_i, through M: the tail adds E_i T p
// for the rest, w_i of it, and E_i (T* - T) p in full.
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "core/scene/scene.h"
#include "integrators/interface/parameters.h"
#include "integrators/walk/volume_walk.h"

namespace pivol {

class SimilarityTail : public WalkEnd {
public:
    explicit SimilarityTail(Parameters& params);  // declares similarity_orders and similarity_depth

    // The reduced scene (every medium a tail serves replaced by its delta-Eddington one) and a
    // copy of `walk`, whose settings the tail's walks share, prepared over it.
    void prepare(const PrepareContext& context, const VolumeWalk& walk);
    // A walk ends in a region whose medium has a reduced form, at its (K+1)-th vertex or later,
    // the first that lies the handover depth inside the surface.
    bool ends_walk(int region, int vertices, FunctionRef<bool(double depth)> deeper_than) const override {
        return m_handover_depth[region] >= 0.0 && vertices >= m_orders && deeper_than(m_handover_depth[region]);
    }
    int fewest_orders() const override { return m_orders; }
    // L_tail above, E_i T p weighted by unscattered_weight(i) and E_i (T* - T) p in full.
    RGB in_scattered(const Vec3& x, const Vec3& w_out, int region, SampleStream& stream, Scratch& scratch,
                     FunctionRef<double(int light)> unscattered_weight) const override;

private:
    int m_orders;
    double m_depth_in_paths;                   // the handover depth in transport mean free paths
    std::unique_ptr<Scene> m_reduced_scene;    // the scene with each served medium reduced
    std::optional<VolumeWalk> m_reduced_walk;  // volpath's walk through it
    const Scene* m_scene = nullptr;            // the scene itself
    const VolumeWalk* m_walk = nullptr;        // the walk that ends here
    std::vector<double> m_handover_depth;      // per region; < 0: not served
};

}  // namespace pivol
