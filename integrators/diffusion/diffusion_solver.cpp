// Finite-volume diffusion on a cell lattice and its conjugate-gradient solve; see diffusion_solver.h.
#include "integrators/diffusion/diffusion_solver.h"

#include "core/base/parallel.h"
#include "core/base/stop_request.h"

namespace pivol {

namespace {

constexpr int k_block = 4096;  // unknowns per parallel task and per partial sum

// The operator A of the system, matrix-free: A x = diag * x - (D/h^2) * sum of the neighbours.
struct DiffusionOperator {
    const DiffusionCells& cells;
    RGB coupling;           // D / h^2
    std::vector<RGB> diag;  // per unknown
    std::vector<RGB> inv_diag;

    DiffusionOperator(const DiffusionCells& c, const RGB& D, const RGB& sigma_a, double A) : cells(c) {
        const double h = cells.lattice.h;
        coupling = D / (h * h);
        diag.resize(cells.unknowns());
        inv_diag.resize(cells.unknowns());
        for (size_t u = 0; u < cells.unknowns(); ++u) {
            RGB d = sigma_a * cells.volume[u];
            for (int f = 0; f < k_cell_faces; ++f) {
                if (cells.neighbours[u][f] >= 0) {
                    d += coupling;
                    continue;
                }
                for (int c = 0; c < 3; ++c) d[c] += D[c] / (h * cells.surface[u][f].zero_at(2.0 * A * D[c]));
            }
            diag[u] = d;
            inv_diag[u] = RGB(1.0) / d;
        }
    }

    RGB apply(size_t u, const std::vector<RGB>& x) const {
        RGB neighbours;
        for (const int v : cells.neighbours[u])
            if (v >= 0) neighbours += x[v];
        return diag[u] * x[u] - coupling * neighbours;
    }
};

int block_count(size_t n) { return int((n + k_block - 1) / k_block); }

// block(b, begin, end) for every block of unknowns, in parallel.
template <typename Block>
void for_blocks(size_t n, const Block& block) {
    parallel_for_index(0, block_count(n),
                       [&](int b) { block(b, size_t(b) * k_block, std::min(n, size_t(b + 1) * k_block)); });
}

// Two sums taken in one pass.
struct RgbPair {
    RGB first, second;
    RgbPair& operator+=(const RgbPair& o) {
        first += o.first;
        second += o.second;
        return *this;
    }
};

// The sum of term(u) over every unknown. Each block's partial sum is added in block order, so the
// result does not depend on the thread count.
template <typename Term>
auto parallel_sum(size_t n, const Term& term) {
    using Sum = decltype(term(size_t(0)));
    std::vector<Sum> partial(block_count(n));
    for_blocks(n, [&](int b, size_t begin, size_t end) {
        for (size_t u = begin; u < end; ++u) partial[b] += term(u);
    });
    Sum total{};
    for (const Sum& s : partial) total += s;
    return total;
}

RGB safe_ratio(const RGB& a, const RGB& b) {
    RGB q;
    for (int c = 0; c < 3; ++c) q[c] = b[c] != 0.0 ? a[c] / b[c] : 0.0;
    return q;
}

RGB sqrt_rgb(const RGB& x) { return {std::sqrt(x.r), std::sqrt(x.g), std::sqrt(x.b)}; }

}  // namespace

size_t DiffusionCells::memory_bytes() const {
    return unknown_of_cell.size() * sizeof(int) +
           unknowns() * (sizeof(cell_of_unknown[0]) + sizeof(neighbours[0]) + sizeof(surface[0]) + sizeof(volume[0]));
}

DiffusionCells make_diffusion_cells(const CellLattice& lattice, const std::vector<char>& inside,
                                    const std::function<SurfaceCrossing(int, int, int, int)>& surface_crossing) {
    DiffusionCells cells;
    cells.lattice = lattice;
    cells.unknown_of_cell.assign(lattice.count(), -1);
    const auto [nx, ny, nz] = lattice.n;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const size_t c = lattice.index(i, j, k);
                if (!inside[c]) continue;
                cells.unknown_of_cell[c] = int(cells.cell_of_unknown.size());
                cells.cell_of_unknown.push_back({i, j, k});
            }
    cells.neighbours.resize(cells.unknowns());
    cells.surface.resize(cells.unknowns());
    cells.volume.resize(cells.unknowns());
    for (size_t u = 0; u < cells.unknowns(); ++u) {
        const auto [i, j, k] = cells.cell_of_unknown[u];
        std::array<double, 3> extent{0.0, 0.0, 0.0};  // along each axis, in cell sizes
        for (int f = 0; f < k_cell_faces; ++f) {
            std::array<int, 3> q{i, j, k};
            q[face_axis(f)] += face_sign(f);
            const bool in_lattice = q[0] >= 0 && q[1] >= 0 && q[2] >= 0 && q[0] < nx && q[1] < ny && q[2] < nz;
            const int v = in_lattice ? cells.unknown_of_cell[lattice.index(q[0], q[1], q[2])] : -1;
            cells.neighbours[u][f] = v;
            if (v < 0) cells.surface[u][f] = surface_crossing(i, j, k, f);
            extent[face_axis(f)] += v < 0 ? cells.surface[u][f].distance / lattice.h : 0.5;
        }
        cells.volume[u] = extent[0] * extent[1] * extent[2];
    }
    return cells;
}

DiffusionSolution solve_diffusion(const DiffusionCells& cells, const RGB& D, const RGB& sigma_a,
                                  const std::vector<RGB>& source, double tolerance, int max_iterations,
                                  double boundary_A) {
    const size_t n = cells.unknowns();
    const DiffusionOperator A(cells, D, sigma_a, boundary_A);
    DiffusionSolution out;
    out.fluence.assign(n, RGB(0.0));
    std::vector<RGB>& x = out.fluence;
    std::vector<RGB> r(n), z(n), p(n), Ap(n);
    for (size_t u = 0; u < n; ++u) r[u] = source[u] * cells.volume[u];
    const RGB b_norm = sqrt_rgb(parallel_sum(n, [&](size_t u) { return r[u] * r[u]; }));
    if (b_norm.is_black()) return out;
    for (size_t u = 0; u < n; ++u) p[u] = z[u] = A.inv_diag[u] * r[u];
    RGB rz = parallel_sum(n, [&](size_t u) { return r[u] * z[u]; });
    out.relative_residual = RGB(1.0);
    for (out.iterations = 0; out.iterations < max_iterations; ++out.iterations) {
        if (out.relative_residual.max() <= tolerance) break;
        poll_stop_request();
        const RGB pAp = parallel_sum(n, [&](size_t u) {
            Ap[u] = A.apply(u, p);
            return p[u] * Ap[u];
        });
        const RGB alpha = safe_ratio(rz, pAp);
        // Both sums in one pass: memory traffic bounds the solve's speed.
        const auto [rr, rz_next] = parallel_sum(n, [&](size_t u) {
            x[u] += alpha * p[u];
            r[u] = r[u] - alpha * Ap[u];
            z[u] = A.inv_diag[u] * r[u];
            return RgbPair{r[u] * r[u], r[u] * z[u]};
        });
        out.relative_residual = safe_ratio(sqrt_rgb(rr), b_norm);
        const RGB beta = safe_ratio(rz_next, rz);
        rz = rz_next;
        for_blocks(n, [&](int, size_t begin, size_t end) {
            for (size_t u = begin; u < end; ++u) p[u] = z[u] + beta * p[u];
        });
    }
    return out;
}

RGB surface_outflow(const DiffusionCells& cells, const RGB& D, const std::vector<RGB>& fluence, double A) {
    const double h = cells.lattice.h;
    RGB total;
    for (size_t u = 0; u < cells.unknowns(); ++u)
        for (int f = 0; f < k_cell_faces; ++f) {
            if (cells.neighbours[u][f] >= 0) continue;
            for (int c = 0; c < 3; ++c)
                total[c] += D[c] * fluence[u][c] / cells.surface[u][f].zero_at(2.0 * A * D[c]) * h * h;
        }
    return total;
}

}  // namespace pivol
