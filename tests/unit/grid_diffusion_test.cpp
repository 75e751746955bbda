// The grid diffusion solve against known answers: the fluence of a point source in an infinite
// homogeneous medium (converging under refinement), energy balance (what the sources put in
// leaves through the surface or is absorbed), and the exitance of a thick slab lit along its
// normal against the closed-form solution of the same equation in one dimension.
#include "integrators/diffusion/grid_diffusion.h"

#include <gtest/gtest.h>

#include "integrators/diffusion/diffusion_solver.h"
#include "tests/unit/render_harness.h"

using namespace pivol;

namespace {

// A cube of (2m + 1)^3 inside cells centred on the origin, cell size h, in a lattice with one
// outside layer; the surface lies on the cube's faces.
DiffusionCells cube_cells(int m, double h) {
    CellLattice lattice;
    lattice.h = h;
    const int n = 2 * m + 3;
    lattice.n = {n, n, n};
    lattice.origin = Vec3(-0.5 * n * h);
    std::vector<char> inside(lattice.count(), 0);
    for (int k = 1; k < n - 1; ++k)
        for (int j = 1; j < n - 1; ++j)
            for (int i = 1; i < n - 1; ++i) inside[lattice.index(i, j, k)] = 1;
    return make_diffusion_cells(lattice, inside, [&](int, int, int, int) { return SurfaceCrossing{0.5 * h, 1.0}; });
}

// The fluence at distance r from a point source of unit power: e^{-sigma_tr r} / (4 pi D r).
double point_source_fluence(double D, double sigma_a, double r) {
    return std::exp(-std::sqrt(sigma_a / D) * r) / (4.0 * k_pi * D * r);
}

// Relative error of the grid's fluence at distance r along +x from a unit point source in the
// centre cell (D = 1/3, sigma_a = 1: sigma_tr = 3, the cube's faces 9 diffusion lengths away).
double point_source_error(double h, double r) {
    const int m = int(std::lround(3.0 / h));
    const DiffusionCells cells = cube_cells(m, h);
    std::vector<RGB> Q(cells.unknowns());
    const int centre = cells.unknown_of_cell[cells.lattice.index(m + 1, m + 1, m + 1)];
    Q[centre] = RGB(1.0 / (h * h * h));
    const DiffusionSolution s = solve_diffusion(cells, RGB(1.0 / 3.0), RGB(1.0), Q, 1e-9, 10000);
    const int at = cells.unknown_of_cell[cells.lattice.index(m + 1 + int(std::lround(r / h)), m + 1, m + 1)];
    const double expected = point_source_fluence(1.0 / 3.0, 1.0, r);
    return std::abs(s.fluence[at].g - expected) / expected;
}

// The medium of the tests below, sigma_a = 0.5, sigma_s = 5, g = 0.8 (sigma'_t = 1.5, 1/sigma_tr =
// 0.77), filling `shape` (JSON), lit along +z by unit irradiance and seen from above.
test::PreparedScene lit_along_z(const std::string& shape) {
    return test::prepare_scene(R"({
      "version": 1,
      "camera": {"type": "pinhole", "eye": [0, 0, 20], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 30},
      "film": {"width": 1, "height": 1, "spp": 1},
      "media": [{"name": "m", "type": "homogeneous", "sigma_a": [0.5, 0.5, 0.5], "sigma_s": [5, 5, 5],
                 "phase": "henyey_greenstein", "g": 0.8}],
      "shapes": [)" + shape + R"(],
      "lights": [{"type": "directional", "to_light": [0, 0, 1], "irradiance": [1, 1, 1]}],
      "integrator": {"type": "direct"}
    })");
}

// A slab whose top face is at z = 0.
test::PreparedScene lit_slab() {
    return lit_along_z(R"({"name": "slab", "type": "box", "min": [-6, -6, -6], "max": [6, 6, 0], "interior": "m"})");
}

}  // namespace

TEST(GridDiffusion, PointSourceFluenceConvergesUnderRefinement) {
    for (const double r : {0.5, 1.0}) {
        const double coarse = point_source_error(0.25, r), medium = point_source_error(0.125, r),
                     fine = point_source_error(0.0625, r);
        EXPECT_LT(medium, coarse) << r;
        EXPECT_LT(fine, medium) << r;
        EXPECT_LT(fine, 0.02) << r;
    }
}

TEST(GridDiffusion, SourcePowerLeavesOrIsAbsorbed) {
    const double h = 0.1;
    const DiffusionCells cells = cube_cells(10, h);
    std::vector<RGB> Q(cells.unknowns());
    for (size_t u = 0; u < Q.size(); ++u) Q[u] = RGB(1.0 + double(u % 7), 2.0, double(u % 3));
    const RGB D(0.3, 0.05, 1.0), sigma_a(0.0, 0.5, 2.0);
    const DiffusionSolution s = solve_diffusion(cells, D, sigma_a, Q, 1e-12, 10000);
    RGB power, absorbed;
    for (size_t u = 0; u < Q.size(); ++u) {
        power += Q[u] * (cells.volume[u] * h * h * h);
        absorbed += sigma_a * s.fluence[u] * (cells.volume[u] * h * h * h);
    }
    const RGB out = surface_outflow(cells, D, s.fluence);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR((out[c] + absorbed[c]) / power[c], 1.0, 1e-8) << c;
}

// A slab of skin-like coefficients, 15 diffusion lengths wide and 8 thick, lit by a directional
// light along its normal. Far from its edges the solve is the half-space's: with
// Q(z) = alpha' sigma'_s E e^{-sigma'_t z}, phi(z) = C e^{-sigma'_t z} + B e^{-sigma_tr z},
// C = alpha' sigma'_s E / (sigma_a - D sigma'_t^2), B = -C (1 + z_b sigma'_t) / (1 + z_b sigma_tr),
// z_b = 2D, and the radiance leaving along the normal is (phi(0) / (4 pi)) (1 + 3/2).
TEST(GridDiffusion, LitSlabMatchesTheOneDimensionalSolution) {
    const double sigma_a = 0.5, sigma_s = 5.0, g = 0.8;  // sigma'_t = 1.5, alpha' = 0.67, 1/sigma_tr = 0.77
    const auto session = lit_slab();
    const double s_reduced = sigma_s * (1.0 - g), t_reduced = sigma_a + s_reduced, albedo = s_reduced / t_reduced;
    const double D = (2.0 * sigma_a + s_reduced) / (3.0 * t_reduced * t_reduced);
    const double sigma_tr = std::sqrt(sigma_a / D), z_b = 2.0 * D;
    const double C = albedo * s_reduced / (sigma_a - D * t_reduced * t_reduced);
    const double B = -C * (1.0 + z_b * t_reduced) / (1.0 + z_b * sigma_tr);
    const double expected = (C + B) * 2.5 / (4.0 * k_pi);
    for (const int resolution : {48, 96}) {
        GridDiffusionSettings settings;
        settings.resolution = resolution;  // h = 0.25, 0.125: sigma'_t h = 0.38, 0.19
        const GridDiffusion grid(session->scene(), session->accel(), 0, settings);
        EXPECT_NEAR(grid.radiance(Vec3(0.0), 1.0).g / expected, 1.0, 0.03) << resolution;
    }
}

// The same slab solved for the light scattered at least once (DiffusionSource::scattered, the
// source sigma'_s E e^{-sigma'_t z}, without alpha'), looked up inside: phi and its gradient
// at depths of a fifth to three transport mean free paths against the closed form
// phi(z) = C e^{-sigma'_t z} + B e^{-sigma_tr z}, C = sigma'_s E / (sigma_a - D sigma'_t^2).
// The gradient is compared on the scale of the flux that leaves, phi(0) / 2D (it changes
// sign near depth 0.3).
TEST(GridDiffusion, InteriorFluenceOfALitSlabMatchesTheOneDimensionalSolution) {
    const double sigma_a = 0.5, sigma_s = 5.0, g = 0.8;
    const auto session = lit_slab();
    const double s_reduced = sigma_s * (1.0 - g), t_reduced = sigma_a + s_reduced;
    const double D = (2.0 * sigma_a + s_reduced) / (3.0 * t_reduced * t_reduced);
    const double sigma_tr = std::sqrt(sigma_a / D), z_b = 2.0 * D;
    const double C = s_reduced / (sigma_a - D * t_reduced * t_reduced);
    const double B = -C * (1.0 + z_b * t_reduced) / (1.0 + z_b * sigma_tr);
    auto phi = [&](double z) { return C * std::exp(-t_reduced * z) + B * std::exp(-sigma_tr * z); };
    auto dphi_dz = [&](double z) {
        return -t_reduced * C * std::exp(-t_reduced * z) - sigma_tr * B * std::exp(-sigma_tr * z);
    };
    GridDiffusionSettings settings;
    settings.source = DiffusionSource::scattered;
    settings.resolution = 96;  // h = 0.125, sigma'_t h = 0.19
    const GridDiffusion grid(session->scene(), session->accel(), 0, settings);
    for (const double depth : {0.13, 0.5, 1.0, 2.0}) {
        const GridDiffusion::Fluence f = grid.interior(Vec3(0.03, -0.02, -depth));
        EXPECT_NEAR(f.phi.g / phi(depth), 1.0, 0.03) << depth;
        // grad phi along +z is minus d phi / d depth.
        const double scale = phi(0.0) / (2.0 * D);
        EXPECT_NEAR(-f.gradient[1].z / scale, dphi_dz(depth) / scale, 0.05) << depth;
        EXPECT_LT(std::abs(f.gradient[1].x) + std::abs(f.gradient[1].y), 0.01 * scale) << depth;
    }
}

// The surface radiance of a sphere lit along its pole is a smooth function of the polar angle
// theta. Near the pole the surface lies nearly parallel to the cells' faces, and the lattice's
// terraces (edges at sqrt(2 R k h)) drew concentric rings: along a meridian over the first six
// terraces, at steps of a twentieth of a cell, the radiance departed from a smooth fit (a
// polynomial in theta^2) by 5.6 % at the default cell size while each cell counted its whole
// cube as medium (DiffusionCells::volume); now 2.3 %.
TEST(GridDiffusion, SphereLitAlongItsPoleHasNoRings) {
    // A sphere of radius 10 of the slab's medium.
    const auto session =
        lit_along_z(R"({"name": "ball", "type": "sphere", "center": [0, 0, 0], "radius": 10, "interior": "m"})");
    GridDiffusionSettings settings;
    settings.resolution = 100;  // h = 0.2: sigma'_t h = 0.3, the default cell size
    const GridDiffusion grid(session->scene(), session->accel(), 0, settings);
    const double R = 10.0, h = grid.cell_size();
    std::vector<double> theta, value;
    for (double s = 0.0; s <= 25.0 * h; s += 0.05 * h) {
        const double t = s / R;
        theta.push_back(t);
        value.push_back(grid.radiance(Vec3(R * std::sin(t) * 0.6, R * std::sin(t) * 0.8, R * std::cos(t)), 1.0).g);
    }
    // Least squares fit a + b theta^2 + c theta^4 (normal equations).
    double A[3][4] = {};
    for (size_t i = 0; i < theta.size(); ++i) {
        const double t2 = theta[i] * theta[i], basis[3] = {1.0, t2, t2 * t2};
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) A[r][c] += basis[r] * basis[c];
            A[r][3] += basis[r] * value[i];
        }
    }
    for (int p = 0; p < 3; ++p)
        for (int r = 0; r < 3; ++r) {
            if (r == p) continue;
            const double f = A[r][p] / A[p][p];
            for (int c = 0; c < 4; ++c) A[r][c] -= f * A[p][c];
        }
    double worst = 0.0;
    for (size_t i = 0; i < theta.size(); ++i) {
        const double t2 = theta[i] * theta[i];
        const double fit = A[0][3] / A[0][0] + A[1][3] / A[1][1] * t2 + A[2][3] / A[2][2] * t2 * t2;
        worst = std::max(worst, std::abs(value[i] - fit) / fit);
    }
    std::printf("radiance near the pole %.5f, largest departure from a smooth fit %.3f %%\n", value.front(),
                100.0 * worst);
    EXPECT_LT(worst, 0.03);
}
