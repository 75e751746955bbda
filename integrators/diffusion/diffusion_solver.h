// The diffusion approximation of multiple scattering, solved on a regular grid of cubic cells
// over an object (Stam 1995, "Multiple scattering as a diffusion process", Sec. 3 and 4;
// Arbree, Walter, Bala 2011, "Heterogeneous Subsurface Scattering Using the Finite Element
// Method", eq. 1-3, who solve the same equation on a finite-element mesh):
//
//   -div(D grad phi) + sigma_a phi = Q       inside the object,
//   phi + 2 A D (n . grad phi) = 0           on its surface (n outward),
//
// phi the fluence, Q the source, D the diffusion coefficient, and the Robin condition the
// extrapolated boundary: the fluence, continued linearly, vanishes at distance 2AD outside the
// surface (A = 1: index-matched; behind a dielectric A(eta) of diffusion_boundary.h).
//
// Cell-centred finite volumes on cells of side h. Between two inside cells the flux per unit
// area is D (phi_i - phi_j) / h. Across a face whose neighbour lies outside, the surface is at
// distance delta from the cell's centre along that axis (found by the caller with rays, so the
// discretisation follows the real surface rather than the staircase of cells). The Robin
// condition puts the zero of the fluence's linear continuation 2AD beyond the surface along its
// normal n, so along the face's axis a at s0 = delta + 2AD / |n_a|, and the flux leaving
// through the face is D phi_i / s0. (With 2AD alone the staircase would lose light through
// every surface that is not aligned with the axes: summed over the faces a unit of tilted
// surface has, sum_a n_a^2 D phi / (|n_a| delta + 2AD), this is D phi / (delta_n + 2AD), the
// true flux.) A cell stands for the volume V_i h^3 between its neighbours' halfway planes and
// the surface crossings (DiffusionCells::volume). Per h^3:
//
//   sum_interior_faces (D/h^2)(phi_i - phi_j) + sum_surface_faces D phi_i / (h s0)
//     + V_i sigma_a phi_i = V_i Q_i,
//
// a symmetric positive definite system (diagonally dominant wherever a cell touches the
// surface or absorbs), solved by Jacobi-preconditioned conjugate gradients for the three
// channels at once. Its reductions sum fixed blocks in a fixed order, so the solution is the
// same whatever the thread count.
#pragma once
#include <array>
#include <functional>
#include <vector>

#include "core/base/color.h"
#include "core/base/math.h"

namespace pivol {

// A regular lattice of cubic cells: cell (i, j, k) spans origin + h [i, i+1] x [j, j+1] x [k, k+1].
struct CellLattice {
    Vec3 origin{0.0};
    double h = 1.0;
    std::array<int, 3> n{0, 0, 0};

    size_t count() const { return size_t(n[0]) * n[1] * n[2]; }
    size_t index(int i, int j, int k) const { return (size_t(k) * n[1] + j) * n[0] + i; }
    Vec3 center(int i, int j, int k) const { return origin + h * Vec3(i + 0.5, j + 0.5, k + 0.5); }
};

// The six faces of a cell, in this order: +x, -x, +y, -y, +z, -z.
constexpr int k_cell_faces = 6;
inline int face_axis(int face) { return face / 2; }
inline int face_sign(int face) { return face % 2 == 0 ? 1 : -1; }

// Where the surface crosses a cell's axis line beyond one of its faces: the distance from the
// cell's centre and |n_a|, the cosine between the surface's normal and that axis.
struct SurfaceCrossing {
    double distance = 0.0, cosine = 1.0;

    // s0 above: where the fluence's linear continuation vanishes, for extrapolation length z_b.
    double zero_at(double z_b) const { return distance + z_b / cosine; }
};

// The cells inside an object, numbered as unknowns, with what the system needs of the surface.
struct DiffusionCells {
    CellLattice lattice;
    std::vector<int> unknown_of_cell;                                // per lattice cell; -1: outside
    std::vector<std::array<int, 3>> cell_of_unknown;                 // (i, j, k) of each unknown
    std::vector<std::array<int, k_cell_faces>> neighbours;           // the unknown across each face; -1: the surface
    std::vector<std::array<SurfaceCrossing, k_cell_faces>> surface;  // across each face without a neighbour
    // Per unknown, the volume it stands for over h^3: along each axis half a cell on each side,
    // or on a side without a neighbour the distance to the surface crossing, so that a cell whose
    // centre lies just inside a curved surface does not count the cube's part outside as medium,
    // and one half a cell deeper counts the slab up to the surface that no cell covers. With the
    // whole cube for every cell, the source under a lit surface (largest there) was overcounted
    // or lost by up to half a cell's worth from terrace to terrace of the lattice's staircase, and
    // a sphere seen along an axis showed concentric rings.
    std::vector<double> volume;

    size_t unknowns() const { return cell_of_unknown.size(); }
    size_t memory_bytes() const;
};

// Numbers the cells flagged `inside` (one flag per lattice cell) and asks `surface_crossing`
// (cell (i, j, k), face) where the surface lies across every face whose neighbour is not
// inside. The lattice's outermost layer must be outside.
DiffusionCells make_diffusion_cells(
    const CellLattice& lattice, const std::vector<char>& inside,
    const std::function<SurfaceCrossing(int i, int j, int k, int face)>& surface_crossing);

struct DiffusionSolution {
    std::vector<RGB> fluence;  // per unknown
    int iterations = 0;
    RGB relative_residual;  // |b - A phi| / |b| per channel at the end
};

// Solves the system above for the source density `source` (per unknown; the cell's power is
// source x volume x h^3), with homogeneous D and sigma_a per channel and the boundary's A, to
// relative residual `tolerance` (or max_iterations).
DiffusionSolution solve_diffusion(const DiffusionCells& cells, const RGB& D, const RGB& sigma_a,
                                  const std::vector<RGB>& source, double tolerance, int max_iterations, double A = 1.0);

// The power leaving through the surface per channel, sum of D phi_i / s0 h^2 over
// the surface faces: equals the source's power less what is absorbed (energy balance).
RGB surface_outflow(const DiffusionCells& cells, const RGB& D, const std::vector<RGB>& fluence, double A = 1.0);

}  // namespace pivol
