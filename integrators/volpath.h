// `volpath`: unbiased volumetric path tracer, the reference every approximation is measured
// against (Novak et al. 2018 STAR, Sec. 4-5; Miller et al. 2019).
//
// - Free flights by delta tracking against the majorant (homogeneous: one constant majorant;
//   grids: the 16^3 majorant grid, empty cells skipped), one majorant for all channels.
// - Chromatic media by spectral tracking (Kutz et al. 2017, Sec. 4): at each tentative
//   collision, scatter or null event with probabilities from the throughput-weighted average
//   of sigma_s and sigma_n over R, G, B, and per-channel weights sigma/(sigma_maj P). Absorption
//   is folded into those weights (no absorption event), so paths end by Russian roulette only.
// - Next-event estimation to every delta light at every scattering vertex, shadow rays by
//   ratio tracking; the uniform environment by light sampling (uniform sphere) and phase
//   sampling combined with the balance heuristic.
// - Russian roulette on the throughput only; index-matched boundaries change the medium and
//   nothing else (they are not vertices and never counted).
//
// | parameter   | type | default  | meaning                                                     |
// |-------------|------|----------|-------------------------------------------------------------|
// | max_depth   | int  | -1       | scattering vertices allowed; -1 unlimited (safety cap 1e6)  |
// | rr_depth    | int  | 3        | vertices before Russian roulette may end a path             |
#pragma once
#include "integrators/integrator.h"

namespace pivol {

class VolPathIntegrator : public Integrator {
public:
    explicit VolPathIntegrator(JsonReader& params);
    std::string name() const override { return "volpath"; }
    void prepare(const Scene& scene, const SceneAccel& accel, BuildLog& log) override;
    RGB radiance(const Ray& ray, SampleStream& stream) const override;
    std::string parameter_summary() const override;

private:
    struct Collision;
    // Samples the next real (scattering) collision along the ray, updating the throughput for
    // every null event passed; false when the ray leaves all media without one.
    bool sample_collision(const Ray& ray, const RayPath& path, RGB& beta, SampleStream& stream, Collision& out) const;
    RGB next_event(const Vec3& x, const Vec3& w_out, int region, SampleStream& stream) const;
    RGB surface_next_event(const Vec3& p, const Vec3& n, SampleStream& stream) const;

    int m_max_depth;
    int m_rr_depth;
    const Scene* m_scene = nullptr;
    const SceneAccel* m_accel = nullptr;
};

}  // namespace pivol
