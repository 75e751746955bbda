// A diffusion solve over one translucent object; see grid_diffusion.h.
#include "integrators/diffusion/grid_diffusion.h"

#include <algorithm>
#include <chrono>

#include "core/base/memory_budget.h"
#include "core/base/parallel.h"
#include "core/base/rng.h"
#include "core/base/stop_request.h"
#include "integrators/diffusion/diffusion_profile.h"
#include "integrators/diffusion/reduced_light.h"

namespace pivol {

namespace {

constexpr int k_environment_directions = 2;  // per source point; n^3 points per cell stratify them further
constexpr int k_max_iterations = 20000;
constexpr int k_cells_per_task = 256;
constexpr double k_smallest_cosine = 0.05;  // bounds s0 where a line grazes the surface
constexpr double k_sample_radius = 2.5;     // of the surface-sample kernel, in cell sizes
// The automatic cell size (automatic_cell_size): GridDiffusionSettings::cell_mean_free_paths,
// bounded in memory (about 150 bytes per inside cell for the system and the solve).
constexpr double k_min_cells = 64, k_max_cells = 512, k_max_lattice_cells = 4.0e6;
// Memory checked before the system is built: the lattice's index and sample tables, and per
// inside cell the system (DiffusionCells) with the solve's six vectors and the source.
constexpr size_t k_bytes_per_lattice_cell = 2 * sizeof(uint32_t) + 1;
constexpr size_t k_bytes_per_inside_cell =
    sizeof(std::array<int, 3>) + sizeof(std::array<int, 6>) + sizeof(std::array<SurfaceCrossing, 6>) + 7 * sizeof(RGB);

// The cell size: `resolution` cells along the longest side, or (0) `mean_free_paths` transport mean
// free paths of the densest channel, between k_min_cells and k_max_cells along the longest side
// and within k_max_lattice_cells in all.
double automatic_cell_size(const Vec3& extent, int resolution, double mean_free_paths, double sigma_t_reduced_max) {
    const double longest = std::max({extent.x, extent.y, extent.z});
    if (resolution > 0) return longest / resolution;
    double h = std::clamp(mean_free_paths / sigma_t_reduced_max, longest / k_max_cells, longest / k_min_cells);
    const double volume = (extent.x + 2.0 * h) * (extent.y + 2.0 * h) * (extent.z + 2.0 * h);
    return std::max(h, std::cbrt(volume / k_max_lattice_cells));
}

// A lattice of cells of side h over the bounds, with one outside cell beyond every face (every
// inside cell's surface faces then have an outside cell behind them).
CellLattice lattice_over(const Bounds3& bounds, double h) {
    const Vec3 extent = bounds.extent();
    CellLattice lattice;
    lattice.h = h;
    for (int a = 0; a < 3; ++a) lattice.n[a] = int(std::ceil(extent[a] / lattice.h)) + 2;
    lattice.origin = bounds.center() - 0.5 * lattice.h * Vec3(lattice.n[0], lattice.n[1], lattice.n[2]);
    return lattice;
}

}  // namespace

double half_space_reflectance(double sigma_a, double sigma_s_reduced, double A) {
    // Where sigma_tr = sigma'_t (sigma'_s = sigma_a) C and B diverge with finite sum: step aside.
    if (std::abs(sigma_s_reduced - sigma_a) < 1e-6 * sigma_a) sigma_a *= 1.0 + 1e-5;
    const double sigma_t = sigma_a + sigma_s_reduced, D = grosjean_coefficient(sigma_a, sigma_s_reduced);
    const double sigma_tr = std::sqrt(sigma_a / D), z_b = 2.0 * A * D;
    const double C = sigma_s_reduced / sigma_t * sigma_s_reduced / (sigma_a - D * sigma_t * sigma_t);
    const double B = -C * (1.0 + z_b * sigma_t) / (1.0 + z_b * sigma_tr);
    return 0.5 * (C + B) / A;
}

bool grid_diffusion_serves(const Scene& scene, int region) {
    const MediumRegion& r = scene.regions[region];
    const Medium& m = scene.media[r.medium];
    return r.shape >= 0 && m.uniform() && !m.textured() && m.scatters() && max_abs_component(r.bounds.extent()) > 0.0;
}

std::unique_ptr<GridDiffusion> GridDiffusion::build(const PrepareContext& context, int region,
                                                    const GridDiffusionSettings& settings) {
    const auto start = std::chrono::steady_clock::now();
    auto grid = std::make_unique<GridDiffusion>(context.scene, context.accel, region, settings);
    const std::string fluence = settings.source == DiffusionSource::scattered ? "scattered" : "multiply scattered";
    context.log.add("diffusion",
                    "grid solve (" + fluence + " light) for shape " +
                        context.scene.shape_label(context.scene.regions[region].shape) + ": " +
                        std::to_string(grid->unknowns()) + " cells of " + std::to_string(grid->cell_size()) + ", " +
                        std::to_string(grid->iterations()) + " CG iterations",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                    grid->memory_bytes());
    return grid;
}

GridDiffusion::GridDiffusion(const Scene& scene, const SceneAccel& accel, int region,
                             const GridDiffusionSettings& settings) {
    const MediumRegion& r = scene.regions[region];
    const Medium& medium = scene.media[r.medium];
    const Coefficients& sigma = medium.unit();
    const RGB sigma_s_reduced = medium.reduced_sigma_s();
    const RGB sigma_t_reduced = sigma.sigma_a + sigma_s_reduced;
    m_boundary = region_boundary(scene, region);
    // Single scattering's reflectance is linear in the albedo: integrated once, for albedo 1.
    const double white_single_scattering = diffuse_single_scattering_reflectance(1.0, medium.phase(), m_boundary);
    for (int c = 0; c < 3; ++c) {
        m_D[c] = grosjean_coefficient(sigma.sigma_a[c], sigma_s_reduced[c]);
        const double albedo = sigma.sigma_s[c] / sigma.sigma_t()[c];
        const double returned = 1.0 - albedo * white_single_scattering;
        const double diffused = half_space_reflectance(sigma.sigma_a[c], sigma_s_reduced[c], m_boundary.A());
        m_source_strength[c] = settings.source == DiffusionSource::scattered
                                   ? sigma_s_reduced[c]
                                   : sigma_s_reduced[c] * sigma_s_reduced[c] / sigma_t_reduced[c] *
                                         (diffused > returned ? returned / diffused : 1.0);
    }

    m_cells.lattice = lattice_over(r.bounds, automatic_cell_size(r.bounds.extent(), settings.resolution,
                                                                 settings.cell_mean_free_paths, sigma_t_reduced.max()));
    // Checked twice: the lattice's tables before the cells are classified, the system after.
    const std::string what =
        scene.file + ": /integrator/grid_resolution: the diffusion grid of shape " + scene.shape_label(r.shape) + " (";
    const size_t lattice_bytes = m_cells.lattice.count() * k_bytes_per_lattice_cell;
    check_memory(what + std::to_string(m_cells.lattice.count()) + " cells)", lattice_bytes);
    find_crossings(accel, r.shape);
    const std::vector<char> inside = inside_cells();
    const size_t inside_count = size_t(std::count(inside.begin(), inside.end(), char(1)));
    check_memory(what + std::to_string(inside_count) + " cells inside)",
                 lattice_bytes + inside_count * k_bytes_per_inside_cell);
    m_cells = make_diffusion_cells(m_cells.lattice, inside,
                                   [&](int i, int j, int k, int face) { return surface_crossing(i, j, k, face); });
    const DiffusionSolution solution =
        solve_diffusion(m_cells, m_D, sigma.sigma_a, sources(scene, accel, region, settings.source_samples),
                        settings.tolerance, k_max_iterations, m_boundary.A());
    m_iterations = solution.iterations;
    place_surface_samples(solution.fluence);
    m_fluence.resize(solution.fluence.size());
    for (size_t u = 0; u < m_fluence.size(); ++u)
        m_fluence[u] = {float(solution.fluence[u].r), float(solution.fluence[u].g), float(solution.fluence[u].b)};
}

size_t GridDiffusion::line_index(int axis, int i, int j, int k) const {
    const auto& n = m_cells.lattice.n;
    if (axis == 0) return size_t(k) * n[1] + j;
    if (axis == 1) return size_t(k) * n[0] + i;
    return size_t(j) * n[0] + i;
}

// One ray along every line of cell centres, per axis, through the whole lattice.
void GridDiffusion::find_crossings(const SceneAccel& accel, int shape) {
    const CellLattice& lattice = m_cells.lattice;
    for (int a = 0; a < 3; ++a) {
        const int u = (a + 1) % 3, v = (a + 2) % 3;
        AxisLines& lines = m_lines[a];
        lines.assign(size_t(lattice.n[u]) * lattice.n[v], {});
        parallel_for_index(0, lattice.n[v], [&](int jv) {
            Scratch scratch;
            CacheLineVector<SceneAccel::SurfaceHit> hits;
            for (int ju = 0; ju < lattice.n[u]; ++ju) {
                std::array<int, 3> cell{0, 0, 0};
                cell[u] = ju;
                cell[v] = jv;
                Vec3 origin = lattice.center(cell[0], cell[1], cell[2]);
                origin[a] = lattice.origin[a];
                Vec3 dir(0.0);
                dir[a] = 1.0;
                accel.shape_hits(Ray{origin, dir}, lattice.n[a] * lattice.h, shape, hits, scratch);
                std::vector<Crossing>& line = lines[line_index(a, cell[0], cell[1], cell[2])];
                for (const SceneAccel::SurfaceHit& hit : hits)
                    line.push_back({lattice.origin[a] + hit.t, hit.normal[a] < 0.0,
                                    std::max(std::abs(hit.normal[a]), k_smallest_cosine)});
                std::sort(line.begin(), line.end(),
                          [](const Crossing& p, const Crossing& q) { return p.coordinate < q.coordinate; });
            }
        });
    }
}

// A cell is inside where the last crossing before its centre, along its x line, enters.
std::vector<char> GridDiffusion::inside_cells() const {
    const CellLattice& lattice = m_cells.lattice;
    std::vector<char> inside(lattice.count(), 0);
    for (int k = 0; k < lattice.n[2]; ++k)
        for (int j = 0; j < lattice.n[1]; ++j) {
            const std::vector<Crossing>& line = m_lines[0][line_index(0, 0, j, k)];
            size_t next = 0;
            bool state = false;
            for (int i = 0; i < lattice.n[0]; ++i) {
                const double x = lattice.center(i, j, k).x;
                for (; next < line.size() && line[next].coordinate < x; ++next) state = line[next].entering;
                inside[lattice.index(i, j, k)] = state;
            }
        }
    return inside;
}

// Along the face's axis, the nearest crossing on that side of the cell's centre, at most h away
// (a line that grazes the surface may disagree with the x lines about a neighbour: then the
// surface is taken at the face's far side, facing the axis).
SurfaceCrossing GridDiffusion::surface_crossing(int i, int j, int k, int face) const {
    const CellLattice& lattice = m_cells.lattice;
    const int a = face_axis(face);
    const std::vector<Crossing>& line = m_lines[a][line_index(a, i, j, k)];
    const double c = lattice.center(i, j, k)[a];
    SurfaceCrossing nearest{lattice.h, 1.0};
    for (const Crossing& x : line) {
        const double along = (x.coordinate - c) * face_sign(face);
        if (along > 0.0 && along < nearest.distance) nearest = {along, x.cosine};
    }
    nearest.distance = std::max(nearest.distance, 1e-3 * lattice.h);
    return nearest;
}

std::vector<RGB> GridDiffusion::sources(const Scene& scene, const SceneAccel& accel, int region, int samples) const {
    const CellLattice& lattice = m_cells.lattice;
    const ReducedLight light(scene, accel, region);
    std::vector<RGB> Q(m_cells.unknowns());
    const int tasks = int((Q.size() + k_cells_per_task - 1) / k_cells_per_task);
    parallel_for_index(0, tasks, [&](int task) {
        const size_t end = std::min(Q.size(), size_t(task + 1) * k_cells_per_task);
        poll_stop_request();
        Scratch scratch;
        for (size_t u = size_t(task) * k_cells_per_task; u < end; ++u) {
            const auto [i, j, k] = m_cells.cell_of_unknown[u];
            SampleStream stream(mix64(scene.seed) ^ mix64(uint64_t(region) << 40 ^ u));
            // Cells at the surface take n^3 stratified points (the source falls off fastest
            // there, and only the points inside count); cells within, whose source varies by
            // e^{-sigma'_t h} ~ e^{-0.3} across them, their centre (bias (sigma'_t h)^2 / 24).
            const bool at_surface = std::count(m_cells.neighbours[u].begin(), m_cells.neighbours[u].end(), -1) > 0;
            const int n = at_surface ? samples : 1;
            RGB sum;
            int inside_points = 0;
            for (int s = 0; s < n * n * n; ++s) {
                const Vec3 stratum(s % n, (s / n) % n, s / (n * n));
                const Vec3 jitter = at_surface ? Vec3(stream.next(), stream.next(), stream.next()) : Vec3(0.5);
                const Vec3 p = lattice.origin + lattice.h * (Vec3(i, j, k) + (stratum + jitter) / double(n));
                bool inside = false;
                const RGB E = light.fluence(p, k_environment_directions, stream, scratch, inside);
                if (!inside) continue;
                sum += E;
                ++inside_points;
            }
            Q[u] = inside_points > 0 ? m_source_strength * sum / double(inside_points) : RGB(0.0);
        }
    });
    return Q;
}

// One sample per surface face: where the face's axis line crosses the surface, the linear
// continuation phi_i (1 - delta / s0) of its cell's fluence, which the Robin condition makes
// vanish at s0.
void GridDiffusion::place_surface_samples(const std::vector<RGB>& fluence) {
    const CellLattice& lattice = m_cells.lattice;
    m_first_sample.assign(lattice.count() + 1, 0);
    for (size_t u = 0; u < m_cells.unknowns(); ++u) {
        const auto [i, j, k] = m_cells.cell_of_unknown[u];
        for (const int v : m_cells.neighbours[u]) m_first_sample[lattice.index(i, j, k) + 1] += v < 0;
    }
    for (size_t c = 0; c < lattice.count(); ++c) m_first_sample[c + 1] += m_first_sample[c];
    m_samples.resize(m_first_sample.back());
    for (size_t u = 0; u < m_cells.unknowns(); ++u) {
        const auto [i, j, k] = m_cells.cell_of_unknown[u];
        uint32_t next = m_first_sample[lattice.index(i, j, k)];
        for (int f = 0; f < k_cell_faces; ++f) {
            if (m_cells.neighbours[u][f] >= 0) continue;
            const SurfaceCrossing& crossing = m_cells.surface[u][f];
            SurfaceSample& sample = m_samples[next++];
            sample.position = lattice.center(i, j, k);
            sample.position[face_axis(f)] += face_sign(f) * crossing.distance;
            for (int c = 0; c < 3; ++c)
                sample.fluence[c] =
                    float(fluence[u][c] * (1.0 - crossing.distance / crossing.zero_at(2.0 * m_boundary.A() * m_D[c])));
        }
    }
}

// Index-matched, the P1 radiance (phi/(4 pi)) (1 + 3 mu / 2); behind a dielectric the exitance
// M = phi/(2A) in the normalised Fresnel lobe (1 - F(mu)) / (c pi) (grid_diffusion.h).
RGB GridDiffusion::radiance(const Vec3& x_o, double mu) const {
    const RGB phi = surface_fluence(x_o);
    if (m_boundary.index_matched()) return phi * (k_inv_4pi * (1.0 + 1.5 * mu));
    return phi * (m_boundary.exit_weight(mu) * k_inv_pi / (2.0 * m_boundary.A()));
}

// phi at x_o: the surface samples within k_sample_radius cell sizes, weighted by a smooth
// compact kernel (1 - d^2/R^2)^2, so the value changes continuously as x_o moves; trilinear
// interpolation of the cells would show the staircase of cells on a curved surface.
RGB GridDiffusion::surface_fluence(const Vec3& x_o) const {
    const CellLattice& lattice = m_cells.lattice;
    const double radius = k_sample_radius * lattice.h, r2_max = radius * radius;
    const Vec3 q = glm::floor((x_o - lattice.origin) / lattice.h);
    // A sample lies between its cell's centre and the next: cells beyond R + h cannot hold one.
    const int reach = int(std::ceil(k_sample_radius + 1.0));
    RGB sum, nearest;
    double weight = 0.0, nearest_d2 = k_infinity;
    for (int dk = -reach; dk <= reach; ++dk)
        for (int dj = -reach; dj <= reach; ++dj)
            for (int di = -reach; di <= reach; ++di) {
                const std::array<int, 3> cell{int(q.x) + di, int(q.y) + dj, int(q.z) + dk};
                if (cell[0] < 0 || cell[1] < 0 || cell[2] < 0 || cell[0] >= lattice.n[0] || cell[1] >= lattice.n[1] ||
                    cell[2] >= lattice.n[2])
                    continue;
                const size_t c = lattice.index(cell[0], cell[1], cell[2]);
                for (uint32_t s = m_first_sample[c]; s < m_first_sample[c + 1]; ++s) {
                    const SurfaceSample& sample = m_samples[s];
                    const Vec3 d = sample.position - x_o;
                    const double d2 = glm::dot(d, d);
                    const RGB phi(sample.fluence[0], sample.fluence[1], sample.fluence[2]);
                    if (d2 < nearest_d2) {
                        nearest_d2 = d2;
                        nearest = phi;
                    }
                    if (d2 >= r2_max) continue;
                    const double w = (1.0 - d2 / r2_max) * (1.0 - d2 / r2_max);
                    sum += w * phi;
                    weight += w;
                }
            }
    const RGB phi = weight > 0.0 ? sum / weight : nearest;
    return RGB(std::max(phi.r, 0.0), std::max(phi.g, 0.0), std::max(phi.b, 0.0));
}

// The unknown of x's cell, or where that cell is outside (x within half a cell of the surface),
// of the inside cell among its 26 neighbours whose centre is nearest x; -1 if none.
int GridDiffusion::inside_cell_near(const Vec3& x) const {
    const CellLattice& lattice = m_cells.lattice;
    const Vec3 q = glm::floor((x - lattice.origin) / lattice.h);
    int best = -1;
    double best_d2 = k_infinity;
    for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
                const int i = int(q.x) + di, j = int(q.y) + dj, k = int(q.z) + dk;
                if (i < 0 || j < 0 || k < 0 || i >= lattice.n[0] || j >= lattice.n[1] || k >= lattice.n[2]) continue;
                const int u = m_cells.unknown_of_cell[lattice.index(i, j, k)];
                if (u < 0) continue;
                if (di == 0 && dj == 0 && dk == 0) return u;
                const Vec3 d = lattice.center(i, j, k) - x;
                if (glm::dot(d, d) < best_d2) {
                    best_d2 = glm::dot(d, d);
                    best = u;
                }
            }
    return best;
}

// Per axis, the fluence's slope on the cell's two faces (from the neighbours, or across the
// surface from the Robin condition's linear continuation, which vanishes at s0), interpolated
// linearly to x: the gradient to second order, where central differences over two cells would
// flatten the steep, curved fluence under the lit surface. phi follows by integrating that
// gradient from the cell's centre.
GridDiffusion::Fluence GridDiffusion::interior(const Vec3& x) const {
    Fluence out;
    const int u = inside_cell_near(x);
    if (u < 0) return out;
    const auto [i, j, k] = m_cells.cell_of_unknown[u];
    const double h = m_cells.lattice.h;
    const Vec3 offset = x - m_cells.lattice.center(i, j, k);
    for (int c = 0; c < 3; ++c) {
        const double phi = m_fluence[u][c];
        auto beyond = [&](int face) {
            const int v = m_cells.neighbours[u][face];
            if (v >= 0) return double(m_fluence[v][c]);
            return phi * (1.0 - h / m_cells.surface[u][face].zero_at(2.0 * m_boundary.A() * m_D[c]));
        };
        double value = phi;
        for (int a = 0; a < 3; ++a) {
            const double below = (phi - beyond(2 * a + 1)) / h, above = (beyond(2 * a) - phi) / h;
            const double t = offset[a] / h + 0.5;  // 0 on the lower face, 1 on the upper
            out.gradient[c][a] = below + t * (above - below);
            value += offset[a] * (below + 0.5 * (t + 0.5) * (above - below));  // the slope halfway to x
        }
        out.phi[c] = std::max(0.0, value);
    }
    return out;
}

size_t GridDiffusion::memory_bytes() const {
    size_t bytes = m_cells.memory_bytes() + m_first_sample.size() * sizeof(uint32_t) +
                   m_samples.size() * sizeof(SurfaceSample) + m_fluence.size() * sizeof(m_fluence[0]);
    for (const AxisLines& lines : m_lines)
        for (const std::vector<Crossing>& line : lines) bytes += sizeof(line) + line.size() * sizeof(Crossing);
    return bytes;
}

}  // namespace pivol
