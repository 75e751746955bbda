// `pi-wkb`: the path-integral approximation of Premoze, Ashikhmin & Shirley 2003 (Sec. 4-5,
// Algorithm 1), as made exact in PHYSICS.md section 1:
//
//   L = L_un + L_ssc + L_msc + L_env
//   L_un, L_ssc: exactly the `direct` integrator (eqs. 15-17), without its environment single
//                scattering, which L_env carries;
//   L_msc (eqs. 18-19, PHYSICS.md 1.7): for each delta light, n_w quasi-MPPs from the medium
//                entry (mpp.h), each with its own total depth l_tot from straight probes
//                (6 axes, 8 diagonals, d_v and w_L: quantiles from min to max), averaged with
//                W_i = 1/n_w (or normalised exp(-A_i)); along each, ds b(x) E T_L(x) w C(w_L . d_v; l) with
//                w = exp(-tau_a)(1 - e^{-l}) (never exp(+l)) and C the zonal convolution of
//                P_MS (exact Poisson-HG mixture, or eq. 12) with the phase function (ms_phase.h);
//   L_env (eqs. 20-21, PHYSICS.md 1.8): uniform sky entering where each path of the first
//                light's bundle (straight paths along d_v if there is no delta light) leaves
//                the medium, weighted by w_b.
// Deterministic per camera ray: spp only antialiases (and averages the direct part's
// samples). Chromatic media with sigma = sigma0 * density build each path once and carry
// l and tau per channel. Biased by construction (an approximation); measured against volpath
// in the README. Not yet: reading B, Gaussian phase functions.
//
// | parameter | type   | default | meaning                                              |
// |-----------|--------|---------|------------------------------------------------------|
// | n_w       | int    | 3       | quasi-MPPs per light (quantiles of the probe depths)  |
// | dl        | number | 0.1     | MPP step in scattering optical depth ...              |
// | dl_growth | number | 0.05    | ... or this fraction of the depth l reached, if larger |
// | l_cap     | number | 1e4     | largest total scattering depth of a path              |
// | weights   | string | action  | W_i: "action" (exp(-A_i), summed to 1; measured best) or "uniform" (1/n_w) |
// | alpha     | number | 1/(4(1-g)) | curvature constant of the action A = tau_a + alpha theta^2/l_tot |
// | phase_ms  | string | exact   | P_MS: "exact" Poisson-HG mixture or "paper" (eq. 12 literally)  |
// | angular   | string | table   | C: "table" (closed form / dense quadrature) or "sampled" (the paper's direction set) |
// | and every parameter of `direct` except env_samples                                  |
#pragma once
#include <vector>

#include "core/ms_phase.h"
#include "integrators/mpp.h"
#include "integrators/single_scatter.h"

namespace pivol {

class PiWkbIntegrator : public Integrator {
public:
    explicit PiWkbIntegrator(JsonReader& params);
    std::string name() const override { return "pi-wkb"; }
    void prepare(const Scene& scene, const SceneAccel& accel, BuildLog& log) override;
    RGB radiance(const Ray& ray, SampleStream& stream) const override;
    std::string parameter_summary() const override;

private:
    RGB multiple_scattering(const Ray& ray, const MediumSegment& seg, SampleStream& stream) const;
    std::vector<double> path_weights(const std::vector<double>& action) const;
    std::vector<double> path_depths(const Vec3& x_in, const Ray& ray, int region, const Vec3& to_light,
                                    double sigma_s_max) const;

    SingleScatterIntegrator m_direct;
    int m_nw;
    double m_dl, m_dl_growth, m_l_cap;
    bool m_action_weights;
    double m_alpha;  // 0: 1/(4(1-g)) of the medium
    MsPhaseMode m_phase_mode;
    MsAngularMode m_angular;
    const Scene* m_scene = nullptr;
    const SceneAccel* m_accel = nullptr;
    std::vector<std::unique_ptr<MsAngularTable>> m_tables;  // per medium; null if it does not scatter
    std::vector<MppMarchParams> m_march;                    // per region
};

}  // namespace pivol
