// pi-wkb's diffuse boundary term (Premoze, Ashikhmin & Shirley 2003, eqs. 20-21; docs/physics.md
// 1.8): the environment entering where each quasi-MPP leaves the medium,
//
//   L_env = sum_i W_i w_b,i int_{4 pi} P_MS(w . d_v; l_b,i) L_env(w) dw,
//
// with w a direction towards the environment and d_v the view direction: P_MS spreads over the
// sphere what would arrive unscattered from d_v, by the scattering depth l_b,i the path had
// reached at its exit (the same deflection convention as eq. 18's C). P_MS is normalised, so a
// constant sky gives sum_i W_i w_b,i L exactly (closed form, no samples, as before maps). Any other
// sky is integrated by multiple importance sampling: one direction from the environment's
// distribution (it finds the sun) and one from a lobe around d_v with P_MS's mean cosine (it
// resolves the narrow P_MS of a shallow exit), balance heuristic. Unbiased for the integral;
// what remains biased is the model itself (the sky enters unoccluded at x', and at the exit
// points alone).
#pragma once
#include <optional>
#include <vector>

#include "core/base/cache_line_vector.h"
#include "core/base/scratch.h"
#include "core/scene/environment.h"
#include "integrators/multiple_scattering/ms_phase.h"

namespace pivol {

class SampleStream;

// One path that left the medium: its weight W_i w_b,i and its scattering depth l_b,i, per channel.
struct SkyExit {
    RGB weight;
    RGB ell;
};

// The term for one medium under one environment (both outlive it).
class SkyBoundaryTerm {
public:
    SkyBoundaryTerm(const Environment& env, const PhaseFunction& single, MsPhaseMode mode);
    RGB radiance(const Vec3& d_v, const CacheLineVector<SkyExit>& exits, SampleStream& stream, Scratch& scratch) const;

private:
    // sum_i W_i w_b,i P_MS(w . d_v; l_b,i) per channel.
    RGB lobes(const Vec3& w, const Vec3& d_v, const CacheLineVector<SkyExit>& exits) const;
    const Environment& m_env;
    std::optional<MultipleScatteringPhase> m_p_ms;  // only for a sky that is not constant
};

}  // namespace pivol
