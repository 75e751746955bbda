// The multiple scattering leaving a homogeneous translucent object, from a diffusion solve
// over its whole volume (diffusion_solver.h) rather than a half-space profile: light that
// crosses a finite object, turns round a non-convex one or enters obliquely goes where the
// object's real shape takes it (docs/physics.md section 7.2).
//
//   Source:   Q(x) = sigma'_s E_ri(x) (Stam 1995, eq. 12): E_ri the reduced unscattered light
//             of reduced_light.h, which the similarity relation attenuates inside the object by
//             sigma'_t = sigma_a + (1 - g) sigma_s. phi is then the fluence of the light
//             scattered at least once (DiffusionSource::scattered, for the walk that ends in
//             diffusion, diffusion_tail.h). For the surface radiance (multiply_scattered) a
//             further alpha' = sigma'_s / sigma'_t makes Q the source of orders >= 2, as photon
//             beam diffusion's multiple-scattering term does (Habel et al. 2013, Sec. 4): the
//             integrators add single scattering exactly.
//             Energy cap, as the beam profile's: at albedo near 1 diffusion returns all the light
//             from a half-space, single scattering included, so with single scattering added
//             exactly it would gain energy. Q is scaled per channel so that the half-space's
//             diffusion reflectance at normal incidence, in closed form (half_space_reflectance),
//             never exceeds 1 - R_ss, what single scattering does not already send back. R_ss is
//             that of uniform incidence (under a sky single scattering returns more than under
//             a light along the normal, and the diffused part, at albedo 1, is all the rest at
//             any incidence): the white furnace holds.
//   Solve:    D = (2 sigma_a + sigma'_s) / (3 sigma'_t^2) (Grosjean, as the beam profile), the
//             extrapolated boundary at 2AD (A = 1 index-matched), on a lattice of cubic cells
//             over the object (by default 0.3 transport mean free paths of the densest channel,
//             0.6 for the walk's tail, at most 4 million cells); a cell counts as inside if its
//             centre is, and stands for the volume up to the surface (DiffusionCells::volume).
//   Inside:   phi and grad phi at any point of the object (interior()): per axis the fluence's
//             slopes on the cell's two faces (across a surface face the Robin condition's linear
//             continuation) interpolated to the point, phi integrated from the cell's centre;
//             what the walk that ends in diffusion scatters at its last vertex.
//   Radiance: the diffusion (P1) radiance L(w) = phi/(4 pi) + (3/(4 pi)) J . w with the flux
//             J = -D grad phi (Stam 1995, eq. 8; Ishimaru 1978, Sec. 9-2). At an index-matched
//             surface the Robin condition gives J . n = phi/2, so what leaves at cosine mu to
//             the normal is L = (phi/(4 pi)) (1 + 3 mu / 2), whose exitance J+ is phi/2; a
//             Lambertian phi/(2 pi) would be 25 % too dark seen along the normal and twice too
//             bright at grazing angles. The tangential flux is left out: it sends no net light
//             out. phi at the surface point comes from the solve's own surface values (one
//             per surface face, by the Robin condition) near it, by a smooth kernel.
//             Behind a dielectric the exitance is M = J . n = phi / (2A) (diffusion_boundary.h),
//             leaving in the normalised Fresnel lobe (1 - F(mu)) / (c pi), as the beam model's.
//             (The P1 radiance inside refracted out, (1 - F(mu)) / eta^2 (phi/(4 pi))
//             (1 + 3 mu' / (2A)), has the same exitance, but is brighter along the normal than
//             the isotropic light of a white furnace: 4.8 % too bright there at eta = 1.3.)
//
// Built once per region in prepare(); radiance() is then a lookup, free of noise.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "accel/scene_accel.h"
#include "integrators/diffusion/diffusion_boundary.h"
#include "integrators/diffusion/diffusion_solver.h"
#include "integrators/interface/prepare_context.h"

namespace pivol {

// What the solve's fluence holds: the light scattered at least once, or (for the surface
// radiance, beside exact single scattering) at least twice, energy-capped (above).
enum class DiffusionSource { multiply_scattered, scattered };

struct GridDiffusionSettings {
    DiffusionSource source = DiffusionSource::multiply_scattered;
    int resolution = 0;  // cells along the region's longest side; 0: from the medium (grid_diffusion.cpp)
    // The automatic cell size in transport mean free paths of the densest channel: for the
    // surface radiance fine enough to resolve the source's e^{-sigma'_t z} under the lit surface
    // (the slab test's error at 0.2-0.4: BENCHMARKS.md, "Grid diffusion (issue 11: a diffusion
    // solve over the object's volume)"); the walk's tail looks up the field deeper,
    // where it is smoother (diffusion_tail.cpp).
    double cell_mean_free_paths = 0.3;
    int source_samples = 2;   // per axis in cells at the surface: their source is the mean of n^3 points
    double tolerance = 1e-4;  // relative residual of the solve
};

// The solve's exitance J+ = phi(0)/(2A) of a semi-infinite medium lit along its normal by unit
// irradiance entering, in closed form: with Q(z) = alpha' sigma'_s e^{-sigma'_t z},
// phi(z) = C e^{-sigma'_t z} + B e^{-sigma_tr z}, C = alpha' sigma'_s / (sigma_a - D sigma'_t^2),
// B = -C (1 + 2AD sigma'_t) / (1 + 2AD sigma_tr), sigma_tr = sqrt(sigma_a / D).
double half_space_reflectance(double sigma_a, double sigma_s_reduced, double A = 1.0);

// Whether the region can have a solve: a uniform, scattering medium filling its own shape, with
// a volume to solve over. Not a textured medium (medium.h): one solve holds one albedo, and a
// texture gives each path its own.
bool grid_diffusion_serves(const Scene& scene, int region);

class GridDiffusion {
public:
    GridDiffusion(const Scene& scene, const SceneAccel& accel, int region, const GridDiffusionSettings& settings);
    // Solves, and adds the solve's size, time and memory to the build log.
    static std::unique_ptr<GridDiffusion> build(const PrepareContext& context, int region,
                                                const GridDiffusionSettings& settings);

    // L_msc leaving the object's surface point x_o at cosine mu to its normal, outside.
    RGB radiance(const Vec3& x_o, double mu) const;
    // The fluence phi and its gradient (per channel) at x inside the object, from x's cell (or,
    // where that centre lies outside, the nearest inside cell), phi clamped at 0; zero where no
    // inside cell is near.
    struct Fluence {
        RGB phi;
        std::array<Vec3, 3> gradient;  // per channel
    };
    Fluence interior(const Vec3& x) const;
    const RGB& diffusion_coefficient() const { return m_D; }

    size_t unknowns() const { return m_cells.unknowns(); }
    int iterations() const { return m_iterations; }
    double cell_size() const { return m_cells.lattice.h; }
    size_t memory_bytes() const;

private:
    // Where each line of cell centres along an axis crosses the surface, with the direction of
    // each crossing; inside-ness and the distances to the surface come from them.
    struct Crossing {
        double coordinate;
        bool entering;
        double cosine;  // |n_a| of the surface's normal there
    };
    using AxisLines = std::vector<std::vector<Crossing>>;

    void find_crossings(const SceneAccel& accel, int shape);
    size_t line_index(int axis, int i, int j, int k) const;
    std::vector<char> inside_cells() const;
    SurfaceCrossing surface_crossing(int i, int j, int k, int face) const;
    std::vector<RGB> sources(const Scene& scene, const SceneAccel& accel, int region, int samples) const;
    int inside_cell_near(const Vec3& x) const;
    RGB surface_fluence(const Vec3& x_o) const;
    void place_surface_samples(const std::vector<RGB>& fluence);

    RGB m_D, m_source_strength;
    DiffusionBoundary m_boundary;
    std::array<AxisLines, 3> m_lines;
    DiffusionCells m_cells;
    int m_iterations = 0;
    // phi on the surface, one sample per surface face, grouped by the cell they belong to:
    // cell c's are m_samples[m_first_sample[c] .. m_first_sample[c + 1]).
    struct SurfaceSample {
        Vec3 position;
        std::array<float, 3> fluence;
    };
    std::vector<uint32_t> m_first_sample;
    std::vector<SurfaceSample> m_samples;
    std::vector<std::array<float, 3>> m_fluence;  // per unknown, for interior()
};

}  // namespace pivol
