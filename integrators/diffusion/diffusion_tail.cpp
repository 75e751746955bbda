// A random walk's remaining orders from a diffusion solve; see diffusion_tail.h.
#include "integrators/diffusion/diffusion_tail.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/scene/shape_measures.h"
#include "integrators/multiple_scattering/ms_phase.h"
#include "integrators/multiple_scattering/ms_regime.h"

namespace pivol {

namespace {
constexpr int k_sky_directions = 1;          // per tail: the walks average them
constexpr double k_direction_memory = 0.05;  // g^K at the automatic K
constexpr int k_min_automatic_orders = 4, k_max_automatic_orders = 1000;
// The solve's cells: the tail looks up the field K scatterings deep, where it varies more
// slowly than under the surface: on skin_torus cells this coarse give the image of the surface
// grid's finer cells for a far shorter solve, and coarser ones darken it (measured in
// BENCHMARKS.md, "mc-diffusion: volpath ending in diffusion (issue 11)").
constexpr double k_cell_mean_free_paths = 0.6;

// The first K with |g|^K <= k_direction_memory, at least k_min_automatic_orders: even for
// isotropic scattering the P1 field is poor within a few mean free paths of the surface
// (measured on an isotropic half-space: BENCHMARKS.md, "mc-diffusion: volpath ending in
// diffusion (issue 11)").
int direction_memory_orders(double g) {
    if (std::abs(g) >= 1.0) return k_max_automatic_orders;
    if (std::abs(g) <= k_direction_memory) return k_min_automatic_orders;
    const int K = int(std::ceil(std::log(k_direction_memory) / std::log(std::abs(g))));
    return std::clamp(K, k_min_automatic_orders, k_max_automatic_orders);
}

// K for a region: in a thick object (reduced optical size tau' = sigma'_t 4V/S above 8, by its
// thinnest channel: ms_regime.h, the bound hybrid uses) the smallest, where light that has
// scattered four times is already deep in an object diffusion describes; in a thin one (below
// 2) until the direction is forgotten; between, geometrically in the same share as hybrid's.
// Measured on the scaled milk sphere (BENCHMARKS.md, "mc-diffusion: volpath ending in diffusion
// (issue 11)"): K = 4 holds at radius 10 mm (tau' 9-25) but not at 1 mm, lit from either side
// (tau' 0.9-2.5), where 29 does.
int automatic_orders(const Scene& scene, int region) {
    const MediumRegion& r = scene.regions[region];
    const Medium& medium = scene.media[r.medium];
    const double g = medium.phase().mean_cosine();
    const RGB share = diffusion_share(medium.unit(), g, mean_chord_length(scene.shapes[r.shape]));
    const double s = share.min(), thin = direction_memory_orders(g), thick = k_min_automatic_orders;
    return int(std::lround(std::exp((1.0 - s) * std::log(thin) + s * std::log(thick))));
}

}  // namespace

DiffusionTail::DiffusionTail(Parameters& p)
    : m_orders(p.integer("mc_orders", -1, -1, 1000000,
                         "scattering vertices a path makes inside a diffusing object before the rest of its light "
                         "comes from the diffusion solve; larger is closer to volpath and noisier; -1: by the object's "
                         "reduced optical size, 4 in thick objects (tau' > 8), in thin ones (tau' < 2) the first K "
                         "at which g^K <= 5 % (29 for g = 0.9), between them in hybrid's proportion")),
      m_depth_in_paths(p.number("mc_depth", 2.0, 0.0, 1e6,
                                "transport mean free paths (1 / sigma'_t of the object's most penetrating channel) a "
                                "vertex must lie inside a diffusing object's surface for its walk to hand over to "
                                "diffusion there; 0: the K scatterings alone decide")) {
    m_grid_settings.source = DiffusionSource::scattered;
    m_grid_settings.cell_mean_free_paths = k_cell_mean_free_paths;
    m_grid_settings.resolution =
        p.integer("grid_resolution", m_grid_settings.resolution, 0, 512,
                  "cells along the longest side of each diffusing object's bounding box; 0: cells of 0.6 transport "
                  "mean free paths, at most 4 million");
}

void DiffusionTail::prepare(const PrepareContext& context) {
    m_scene = &context.scene;
    m_grids.clear();
    m_light.clear();
    m_grids.resize(context.scene.regions.size());
    m_light.resize(context.scene.regions.size());
    m_orders_of_region.assign(context.scene.regions.size(), 0);
    m_handover_depth.assign(context.scene.regions.size(), 0.0);
    m_fewest_orders = std::numeric_limits<int>::max();
    for (size_t i = 0; i < context.scene.regions.size(); ++i) {
        if (!grid_diffusion_serves(context.scene, int(i))) continue;
        m_orders_of_region[i] = m_orders >= 0 ? m_orders : automatic_orders(context.scene, int(i));
        m_fewest_orders = std::min(m_fewest_orders, m_orders_of_region[i]);
        // 0 x infinity (a channel neither scattering nor absorbing) is "no depth asked".
        if (m_depth_in_paths > 0.0)
            m_handover_depth[i] =
                m_depth_in_paths *
                context.scene.media[context.scene.regions[i].medium].longest_transport_mean_free_path();
        char depth[32];
        std::snprintf(depth, sizeof depth, "%.3g", m_handover_depth[i]);
        context.log.add("diffusion",
                        "walks in shape " + context.scene.shape_label(context.scene.regions[i].shape) +
                            " hand over to diffusion after " + std::to_string(m_orders_of_region[i]) +
                            " scatterings, at least " + depth + " inside its surface",
                        0.0, 0);
        m_grids[i] = GridDiffusion::build(context, int(i), m_grid_settings);
        m_light[i] = std::make_unique<ReducedLight>(context.scene, context.accel, int(i));
    }
}

// One reduced arrival scattered at x towards w_out. Of E' (attenuated by sigma'_t over the
// length inside), the part that arrives unscattered, E' e^{-g sigma_s length} = E e^{-sigma_t
// length}, is a true delta beam and scatters by the phase function p itself. The rest is light
// the similarity relation counts as unscattered because it was scattered forward: n >= 1 times
// (Poisson with mean l = sigma_s length, given one), so it arrives spread as the n-fold
// convolution of p and scatters as p convolved n + 1 times, HG(g^{n+1}) for Henyey-Greenstein
// (docs/physics.md 1.5). That mixture is replaced by the one HG lobe of the same mean cosine,
// g g_MS(l), g_MS(l) = (e^{-l(1-g)} - e^{-l}) / (1 - e^{-l}) (the stand-in docs/physics.md 1.5
// names). Scattering the whole of E' by p instead put the forward-scattered light into p's sharp
// peak: the milk sphere lit from behind too bright at small K, and too little of it sideways
// and back (measured in BENCHMARKS.md, "mc-diffusion: volpath ending in diffusion (issue 11)";
// docs/physics.md 7.4). The unscattered part is what next-event estimation
// takes at x, so it carries that estimate's MIS weight against light segments.
RGB DiffusionTail::scattered_arrival(const RGB& E, const Vec3& to_light, double inside_length, const Vec3& w_out,
                                     const Medium& medium, double unscattered_weight) {
    const PhaseFunction& phase = medium.phase();
    const double g = phase.mean_cosine(), p = phase.eval(-to_light, w_out);
    RGB L;
    for (int c = 0; c < 3; ++c) {
        const double ell = medium.unit().sigma_s[c] * inside_length;
        const double unscattered = E[c] * std::exp(-g * ell);
        const double spread = HenyeyGreensteinPhase{g * ms_mean_cosine_exact(g, ell)}.eval(-to_light, w_out);
        L[c] = unscattered_weight * unscattered * p + (E[c] - unscattered) * spread;
    }
    return L;
}

RGB DiffusionTail::in_scattered(const Vec3& x, const Vec3& w_out, int region, SampleStream& stream, Scratch& scratch,
                                FunctionRef<double(int light)> unscattered_weight) const {
    const Medium& medium = m_scene->media[m_scene->regions[region].medium];
    RGB reduced;
    const bool inside = m_light[region]->visit(
        x, k_sky_directions, stream, scratch, [&](const RGB& E, const Vec3& to_light, double inside_length, int light) {
            const double weight = light >= 0 ? unscattered_weight(light) : 1.0;
            reduced += scattered_arrival(E, to_light, inside_length, w_out, medium, weight);
        });
    if (!inside) reduced = RGB(0.0);  // x a few ulps outside: the reduced light's rays could not tell
    const GridDiffusion& grid = *m_grids[region];
    const GridDiffusion::Fluence f = grid.interior(x);
    const double g = medium.phase().mean_cosine();
    RGB diffuse;
    for (int c = 0; c < 3; ++c)
        diffuse[c] = std::max(
            0.0, (f.phi[c] - 3.0 * g * grid.diffusion_coefficient()[c] * glm::dot(f.gradient[c], w_out)) * k_inv_4pi);
    return reduced + diffuse;
}

}  // namespace pivol
