// Quasi most probable paths (Premoze et al. 2003, Sec. 4.2-4.3; docs/physics.md 1.3-1.4).
// The direction turns uniformly on the great circle from the view direction d_v to the light
// direction w_L as the path's scattering optical depth grows (the frame-free slerp; the
// paper's eqs. 9/11 rotate the wrong way), and the step length follows the local scattering
// coefficient, so the path goes straight through empty space. Reading A: each path has a
// fixed total depth l_tot and continues straight along w_L once it has reached it.
#pragma once

#include "accel/scene_accel.h"
#include "core/base/function_ref.h"

namespace pivol {

// The direction field beta(t), t = l / l_tot in [0, 1].
class MppDirection {
public:
    MppDirection(const Vec3& from, const Vec3& to);
    Vec3 at(double t) const;
    double angle() const { return m_theta; }

private:
    Vec3 m_from, m_to, m_ortho;
    double m_theta, m_sin_theta;
};

struct MppStep {
    Vec3 start, end;  // the step is the straight segment between these
    Vec3 x;           // midpoint of the step
    double ds;        // step length
    double density;   // density (1 for homogeneous media) at x
    double depth;     // density optical depth from the entry to x: l_c = sigma_s,c * depth
};

struct MppExit {
    Vec3 x{0.0};         // where the march ended
    double depth = 0.0;  // density optical depth reached there
    bool left_region = false;
    bool reached_total = false;  // only with MppMarchParams::stop_at_total
    int steps = 0;
};

struct MppMarchParams {
    double dl = 0.1;          // step in scattering optical depth ...
    double dl_growth = 0.05;  // ... or this fraction of the depth l reached, if larger
    double max_step = 1.0;    // longest step, scene units
    int max_steps = 100000;
    // End the march exactly at depth_total (reading B builds each sample as the end of its own
    // path) instead of continuing straight along the light direction (reading A).
    bool stop_at_total = false;
};

// Marches a quasi-MPP of total density depth `depth_total` through `region` from x_in, calling
// visit(step) for each step; `sigma_s_max` (per unit density) turns dl into density depth.
// The path ends where it leaves the region, or after max_steps, or when visit returns false,
// or (stop_at_total) at depth_total.
// `direction(x, t)` is the tangent at x after the fraction t = l / l_tot of the turn; a point
// light's direction changes along the path, so the end direction is the one seen from x.
// Both callbacks are FunctionRefs: a march runs for every camera ray, where std::function would
// allocate for its captures.
using MppDirectionField = FunctionRef<Vec3(const Vec3& x, double t)>;
using MppStepVisitor = FunctionRef<bool(const MppStep&)>;
MppExit march_mpp(const Scene& scene, const SceneAccel& accel, int region, const Vec3& x_in,
                  MppDirectionField direction, double depth_total, double sigma_s_max, const MppMarchParams& params,
                  Scratch& scratch, MppStepVisitor visit);
// The same with one end direction for the whole path.
MppExit march_mpp(const Scene& scene, const SceneAccel& accel, int region, const Vec3& x_in, const MppDirection& dir,
                  double depth_total, double sigma_s_max, const MppMarchParams& params, Scratch& scratch,
                  MppStepVisitor visit);

// Density at x of the medium filling `region` (1 everywhere for a homogeneous medium).
double region_density(const Scene& scene, int region, const Vec3& x);

}  // namespace pivol
