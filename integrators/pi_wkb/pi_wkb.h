// `pi-wkb`: the path-integral approximation of Premoze, Ashikhmin & Shirley 2003 (Sec. 4-5,
// Algorithm 1), as made exact in docs/physics.md section 1:
//
//   L = L_un + L_ssc + L_msc + L_env
//   L_un, L_ssc: exactly the `direct` integrator (eqs. 15-17), without its environment single
//                scattering, which L_env carries;
//   L_msc (eqs. 18-19, docs/physics.md 1.7): for each delta light, n_w quasi-MPPs from the medium
//                entry (mpp.h), each with its own total depth l_tot from straight probes
//                (6 axes, 8 diagonals, d_v and w_L: quantiles from min to max), averaged with
//                W_i = 1/n_w (or normalised exp(-A_i)); along each, ds b(x) E T_L(x) w C(w_L . d_v; l) with
//                w = exp(-tau_a)(1 - e^{-l}) (never exp(+l)) and C the zonal convolution of
//                P_MS (exact Poisson-HG mixture, or eq. 12) with the phase function (ms_phase.h);
//   L_env (eqs. 20-21, docs/physics.md 1.8): the sky entering where each path of the first
//                light's bundle (straight paths along d_v if there is no delta light) leaves
//                the medium, weighted by w_b and integrated against P_MS(l_b) around d_v
//                (sky_boundary.h: closed form for a constant sky, one MIS pair of directions
//                per camera sample for a map).
//   ms = diffusion | auto (docs/physics.md section 8): in a homogeneous medium inside a shape,
//                L_msc and L_env are replaced, where the view ray enters the shape, by the
//                diffusion BSSRDF's multiple scattering (diffusion_bssrdf.h) plus `direct`'s
//                single scattering of the environment: everywhere (diffusion), or per channel
//                in the share that the medium's regime gives diffusion (auto, ms_regime.h),
//                blending the two estimates in between. The `hybrid` integrator is pi-wkb with
//                ms = auto.
//   path = B (docs/physics.md 1.4, for experiments): the k-th sample is the end point of its own
//                quasi-MPP of total depth l_k (rebuilt from the entry: O(N^2) steps), up to
//                where that end point leaves the medium; there is one such curve per light,
//                so n_w and the probes do not apply.
// Deterministic per camera ray under a constant sky: spp only antialiases (and averages the
// direct part's samples and a map's sky samples). Chromatic media with sigma = sigma0 * density build each path once
// and carry l and tau per channel. A point light's direction is taken from each step's position, both as the end
// direction of the path's turn and in C. Biased by construction (an approximation); measured against volpath in
// docs/integrators.md, "pi-wkb".
//
// Parameters (all of `direct`'s but env_samples, then its own): docs/integrators.md, written from
// the declarations in the constructor.
#pragma once
#include <vector>

#include "integrators/diffusion/diffusion_bssrdf.h"
#include "integrators/direct/direct.h"
#include "integrators/multiple_scattering/ms_phase.h"
#include "integrators/pi_wkb/mpp.h"
#include "integrators/pi_wkb/sky_boundary.h"

namespace pivol {

// The `ms` parameter: which estimator serves multiple scattering in homogeneous media in shapes.
enum class MsModel { wkb, diffusion, automatic };

class PiWkbIntegrator : public Integrator {
public:
    // `name`: "pi-wkb" (ms defaults to wkb) or "hybrid" (ms defaults to auto).
    PiWkbIntegrator(Parameters& params, std::string name);
    std::string name() const override { return m_name; }
    void prepare(const PrepareContext& context) override;
    RGB radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const override;

private:
    ViewLeg leg(const Ray& ray, const RayPath& path, SampleStream& stream, Scratch& scratch) const;  // specular_chain.h
    struct SegmentContext;
    struct PathResult {
        RGB msc;  // sum over the path of b E T_L w C ds
        MppExit exit;
        double action = 0.0;
    };
    RGB multiple_scattering(const Ray& ray, const MediumSegment& seg, SampleStream& stream, Scratch& scratch) const;
    void prepare_diffusion(const PrepareContext& context);
    void prepare_path_integral(const PrepareContext& context);
    RGB segment_diffusion_share(const MediumSegment& seg) const;  // of the segment's multiple scattering
    // Adds the bundle's multiple scattering to L_msc and, with collect_sky, its exits to `sky`.
    void add_bundle(const SegmentContext& ctx, int light, const Vec3& to_light, bool collect_sky, RGB& L_msc,
                    CacheLineVector<SkyExit>& sky) const;
    PathResult path_a(const SegmentContext& ctx, int light, MppDirectionField dir, double total) const;
    PathResult path_b(const SegmentContext& ctx, int light, MppDirectionField dir) const;
    RGB source(const SegmentContext& ctx, int light, const Vec3& x, double depth, double d_depth, const RGB& w,
               const RGB& T) const;
    RGB light_transmittance(const SegmentContext& ctx, int light, const Vec3& x) const;
    double probe_density_depth(int region, const Vec3& x, const Vec3& d, double length) const;
    // A bundle of paths' buffers (add_bundle runs for every camera ray and light): leased by
    // add_bundle from the scratch, filled by the helpers below, never allocated per ray once warm.
    struct BundleScratch {
        RayPath probe;
        CacheLineVector<Vec3> probe_dirs;
        CacheLineVector<double> probe_depths, totals, action, weights;
        CacheLineVector<PathResult> paths;
    };
    void path_weights(BundleScratch& scratch) const;  // scratch.action -> scratch.weights
    void path_depths(const Vec3& x_in, const Ray& ray, int region, const Vec3& to_light, double sigma_s_max,
                     BundleScratch& scratch) const;  // -> scratch.totals

    std::string m_name;
    DirectIntegrator m_direct;
    MsModel m_ms;
    DiffusionBssrdf m_bssrdf;
    int m_nw;
    bool m_probe_axes = false, m_probe_diagonals = false, m_probe_view = false, m_probe_light = false;
    bool m_reading_b;
    double m_dl, m_dl_growth, m_l_cap, m_epsilon;
    bool m_action_weights;
    double m_alpha;  // 0: 1/(4(1-g)) of the medium
    MsPhaseMode m_phase_mode;
    MsAngularMode m_angular;
    const Scene* m_scene = nullptr;
    const SceneAccel* m_accel = nullptr;
    std::vector<std::unique_ptr<MsAngularTable>> m_tables;  // per medium; null if it does not scatter
    std::vector<std::unique_ptr<SkyBoundaryTerm>> m_sky;    // the same
    std::vector<MppMarchParams> m_march;                    // per region
    std::vector<RGB> m_diffusion_share;                     // per region, per channel
};

}  // namespace pivol
