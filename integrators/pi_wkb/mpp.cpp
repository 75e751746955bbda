// Quasi-MPP direction field and marching.
#include "integrators/pi_wkb/mpp.h"

#include <optional>

#include "core/base/stop_request.h"

namespace pivol {

MppDirection::MppDirection(const Vec3& from, const Vec3& to)
    : m_from(from), m_to(to), m_theta(angle_between(from, to)), m_sin_theta(std::sin(m_theta)) {
    // Used only when w_L = -d_v: any turning plane is as probable; a deterministic one
    // (never cross(d, z), which degenerates at d = +-z).
    m_ortho = Frame::from_normal(from).s;
}

Vec3 MppDirection::at(double t) const {
    t = std::clamp(t, 0.0, 1.0);
    if (m_theta < 1e-4) return glm::normalize((1.0 - t) * m_from + t * m_to);
    if (k_pi - m_theta < 1e-4) return std::cos(t * k_pi) * m_from + std::sin(t * k_pi) * m_ortho;
    return (std::sin((1.0 - t) * m_theta) * m_from + std::sin(t * m_theta) * m_to) / m_sin_theta;
}

double region_density(const Scene& scene, int region, const Vec3& x) {
    return scene.media[scene.regions[region].medium].density_at(x);
}

MppExit march_mpp(const Scene& scene, const SceneAccel& accel, int region, const Vec3& x_in, const MppDirection& dir,
                  double depth_total, double sigma_s_max, const MppMarchParams& params, Scratch& scratch,
                  MppStepVisitor visit) {
    return march_mpp(
        scene, accel, region, x_in, [&](const Vec3&, double t) { return dir.at(t); }, depth_total, sigma_s_max, params,
        scratch, visit);
}

namespace {
// Distances from x below this are within the float precision of the boundary queries.
double clearance(const Vec3& x) { return 1e-5 * (max_abs_component(x) + 1.0); }

// Where the straight line from the exit point x along d meets the region again, just inside
// it; none if it never does. A path that leaves a non-convex object (a torus's inner side) and
// would stop there instead goes on where the light would: stopping made the depth a path
// reaches, and so the image, jump where the path grazes the surface. Gaps thinner than the
// clearance count as no gap.
std::optional<Vec3> reentry(const SceneAccel& accel, int region, const Vec3& x, const Vec3& d, RayPath& path) {
    const double gap = clearance(x);
    accel.trace(Ray{x, d}, k_infinity, path);
    for (const MediumSegment& s : path.segments)
        if (s.region == region && s.t0 > gap) return x + (s.t0 + std::min(0.5 * (s.t1 - s.t0), gap)) * d;
    return std::nullopt;
}
}  // namespace

MppExit march_mpp(const Scene& scene, const SceneAccel& accel, int region, const Vec3& x_in,
                  MppDirectionField direction, double depth_total, double sigma_s_max, const MppMarchParams& params,
                  Scratch& scratch, MppStepVisitor visit) {
    const auto lease = scratch.take<RayPath>();
    RayPath& path = *lease;
    MppExit exit;
    exit.x = x_in;
    Vec3 x = x_in;
    double depth = 0.0, rho_last = 0.0;
    const double inv_total = depth_total > 0.0 ? 1.0 / depth_total : 0.0;
    const double min_step = 1e-9 * params.max_step;
    for (; exit.steps < params.max_steps; ++exit.steps) {
        poll_stop_request();
        const double ell = sigma_s_max * depth;
        const double d_depth = std::max(params.dl, params.dl_growth * ell) / std::max(sigma_s_max, 1e-300);
        // Sized by the density where the last step's midpoint was (the density at x only
        // sizes the step; one lookup fewer per step).
        const double rho0 = exit.steps == 0 ? region_density(scene, region, x) : rho_last;
        double ds = std::clamp(d_depth / std::max(rho0, 1e-12), min_step, params.max_step);
        if (params.stop_at_total) ds = std::min(ds, std::max(depth_total - depth, 0.0) / std::max(rho0, 1e-12));
        // Midpoint (RK2): direction and density half a step ahead.
        const Vec3 x_half = x + 0.5 * ds * direction(x, depth * inv_total);
        const double rho_half = region_density(scene, region, x_half);
        const Vec3 beta = direction(x_half, (depth + 0.5 * rho_half * ds) * inv_total);
        // Where does this step leave the region? The first interval of the region along the
        // step that starts at x tells. One that starts within the clearance counts as starting
        // at x: the entry point lies a few float ulps inside, and Embree, which intersects in
        // single precision, may hit the entry surface again just ahead; the march then started
        // "outside" and the pixel lost its multiple scattering (black speckles on a mesh).
        accel.trace(Ray{x, beta}, ds, path);
        double inside = 0.0;
        for (const MediumSegment& s : path.segments)
            if (s.region == region && s.t0 <= clearance(x)) inside = s.t1;
        const bool leaves = inside < ds;
        ds = std::max(std::min(ds, inside), 0.0);
        if (ds > 0.0) {
            const Vec3 xm = x + 0.5 * ds * beta, end = x + ds * beta;
            const double rho = region_density(scene, region, xm);
            rho_last = rho;
            if (!visit({x, end, xm, ds, rho, depth + 0.5 * rho * ds})) return exit;
            x = end;
            depth += rho * ds;
        }
        exit.x = x;
        exit.depth = depth;
        if (leaves) {
            // Straight on through the gap (nothing scatters there, so the direction, a
            // function of the depth, does not turn): into the region again where the line meets
            // it, or out for good.
            const std::optional<Vec3> back_in = reentry(accel, region, x, beta, path);
            if (!back_in) {
                exit.left_region = true;
                return exit;
            }
            x = *back_in;
        }
        // The density at the step's midpoint may differ from rho0 that sized it: land within a
        // relative 1e-6 of the total, or step on with the depth still missing.
        if (params.stop_at_total && depth >= depth_total * (1.0 - 1e-6)) {
            exit.reached_total = true;
            return exit;
        }
    }
    return exit;
}

}  // namespace pivol
