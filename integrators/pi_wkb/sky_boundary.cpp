// pi-wkb's diffuse boundary term; see sky_boundary.h.
#include "integrators/pi_wkb/sky_boundary.h"

#include "core/base/rng.h"

namespace pivol {

SkyBoundaryTerm::SkyBoundaryTerm(const Environment& env, const PhaseFunction& single, MsPhaseMode mode) : m_env(env) {
    if (!env.is_constant()) m_p_ms.emplace(single, mode);
}

RGB SkyBoundaryTerm::lobes(const Vec3& w, const Vec3& d_v, const CacheLineVector<SkyExit>& exits) const {
    const double cos_theta = glm::dot(w, d_v);
    RGB sum;
    for (const SkyExit& e : exits) {
        RGB p;
        p.r = m_p_ms->eval(cos_theta, e.ell.r);
        // A grey medium has one depth for all channels: one evaluation.
        p.g = e.ell.g == e.ell.r ? p.r : m_p_ms->eval(cos_theta, e.ell.g);
        p.b = e.ell.b == e.ell.r ? p.r : m_p_ms->eval(cos_theta, e.ell.b);
        sum += e.weight * p;
    }
    return sum;
}

RGB SkyBoundaryTerm::radiance(const Vec3& d_v, const CacheLineVector<SkyExit>& exits, SampleStream& stream,
                              Scratch& scratch) const {
    const Environment& env = m_env;
    RGB total_weight;
    for (const SkyExit& e : exits) total_weight += e.weight;
    if (total_weight.is_black() || !m_p_ms) return total_weight * env.mean();
    // The lobe technique: pick an exit by its share of the weight, then a direction around d_v
    // from a lobe with that exit's P_MS mean cosine (at its largest depth: the broadest lobe).
    const auto lobe_lease = scratch.take<CacheLineVector<QuadratureLobe>>();
    const auto share_lease = scratch.take<CacheLineVector<double>>();
    CacheLineVector<QuadratureLobe>& lobe = *lobe_lease;
    CacheLineVector<double>& share = *share_lease;
    lobe.clear();
    share.clear();
    for (const SkyExit& e : exits) {
        lobe.emplace_back(m_p_ms->single(), m_p_ms->mean_cosine(e.ell.max()));
        share.push_back(e.weight.mean() / total_weight.mean());
    }
    auto lobe_pdf = [&](const Vec3& w) {
        double p = 0.0;
        for (size_t i = 0; i < exits.size(); ++i) p += share[i] * lobe[i].pdf(d_v, w);
        return p;
    };
    // One sample of each technique; with the balance heuristic each contributes f / (p_env + p_lobe).
    auto estimate = [&](const Vec3& w, const RGB& L) {
        const double p = env.pdf(w) + lobe_pdf(w);
        return p > 0.0 && !L.is_black() ? lobes(w, d_v, exits) * L / p : RGB(0.0);
    };
    const EnvironmentSample s = env.sample(stream.next2());
    RGB L = estimate(s.dir, s.radiance);
    const double pick = stream.next();
    size_t i = 0;
    double below = share[0];  // the shares up to and including exit i
    while (i + 1 < exits.size() && pick >= below) below += share[++i];
    const Vec3 w = lobe[i].sample(d_v, stream.next2());
    return L + estimate(w, env.radiance(w));
}

}  // namespace pivol
