// A random walk's remaining orders from a diffusion solve; see diffusion_tail.h.
#include "integrators/diffusion/diffusion_tail.h"

#include <algorithm>
#include <cmath>

namespace pivol {

namespace {
constexpr int k_sky_directions = 1;          // per tail: the walks average them
constexpr double k_direction_memory = 0.05;  // g^K at the automatic K
constexpr int k_min_automatic_orders = 4, k_max_automatic_orders = 1000;
// The solve's cells: the tail looks up the field K scatterings deep, where it varies more
// slowly than under the surface. Measured on skin_torus (128x96, 256 spp): cells of 0.44 mm
// (0.65 transport mean free paths in blue) give the image of 0.235 mm cells to 0.1 % of its
// mean in each channel, for a solve of 1.0 s instead of 7.5 s; 0.875 mm (1.3) are 0.5 % darker.
constexpr double k_cell_mean_free_paths = 0.6;

// The first K with |g|^K <= k_direction_memory, at least k_min_automatic_orders: even for
// isotropic scattering the P1 field is poor within a few mean free paths of the surface
// (measured on an isotropic half-space: -6 % at K = 0, -2 % at 4).
int automatic_orders(double g) {
    if (std::abs(g) >= 1.0) return k_max_automatic_orders;
    if (std::abs(g) <= k_direction_memory) return k_min_automatic_orders;
    const int K = int(std::ceil(std::log(k_direction_memory) / std::log(std::abs(g))));
    return std::clamp(K, k_min_automatic_orders, k_max_automatic_orders);
}
}  // namespace

DiffusionTail::DiffusionTail(Parameters& p)
    : m_orders(p.integer("mc_orders", -1, -1, 1000000,
                         "scattering vertices a path makes inside a diffusing object before the rest of its light "
                         "comes from the diffusion solve; larger is closer to volpath and noisier; -1: the first K at "
                         "which g^K <= 5 % (14 for g = 0.8, 29 for g = 0.9; at least 4)")) {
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
    for (size_t i = 0; i < context.scene.regions.size(); ++i) {
        if (!grid_diffusion_serves(context.scene, int(i))) continue;
        const double g = context.scene.media[context.scene.regions[i].medium].phase().mean_cosine();
        m_orders_of_region[i] = m_orders >= 0 ? m_orders : automatic_orders(g);
        m_grids[i] = GridDiffusion::build(context, int(i), m_grid_settings);
        m_light[i] = std::make_unique<ReducedLight>(context.scene, context.accel, int(i));
    }
}

RGB DiffusionTail::in_scattered(const Vec3& x, const Vec3& w_out, int region, SampleStream& stream) const {
    const PhaseFunction& phase = m_scene->media[m_scene->regions[region].medium].phase();
    RGB reduced;
    const bool inside = m_light[region]->visit(x, k_sky_directions, stream, [&](const RGB& E, const Vec3& to_light) {
        reduced += E * phase.eval(-to_light, w_out);
    });
    if (!inside) reduced = RGB(0.0);  // x a few ulps outside: the reduced light's rays could not tell
    const GridDiffusion& grid = *m_grids[region];
    const GridDiffusion::Fluence f = grid.interior(x);
    const double g = phase.mean_cosine();
    RGB diffuse;
    for (int c = 0; c < 3; ++c)
        diffuse[c] = std::max(
            0.0, (f.phi[c] - 3.0 * g * grid.diffusion_coefficient()[c] * glm::dot(f.gradient[c], w_out)) * k_inv_4pi);
    return reduced + diffuse;
}

}  // namespace pivol
