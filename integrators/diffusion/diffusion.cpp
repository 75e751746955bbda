// Single scattering plus a diffusion BSSRDF; see diffusion.h.
#include "integrators/diffusion/diffusion.h"

namespace pivol {

DiffusionIntegrator::DiffusionIntegrator(Parameters& p) : m_direct(p), m_bssrdf(p) {}

void DiffusionIntegrator::prepare(const PrepareContext& context) {
    m_scene = &context.scene;
    m_accel = &context.accel;
    m_direct.prepare(context);
    m_bssrdf.prepare(context, m_direct.lights().shadow_method());
}

RGB DiffusionIntegrator::radiance(const Ray& ray, SampleStream& stream) const {
    thread_local RayPath path;
    m_accel->trace(ray, k_infinity, path);
    RGB L = m_direct.radiance_along(ray, path, stream);
    RGB T_view(1.0);
    for (const MediumSegment& seg : path.segments) {
        if (m_bssrdf.serves(seg))
            L += T_view * m_bssrdf.radiance(ray.at(seg.t0), seg.entry_normal, -ray.dir, seg.region, stream);
        T_view *= exp_neg(optical_depth(m_scene->media[m_scene->regions[seg.region].medium], ray, seg.t0, seg.t1));
        if (T_view.max() < 1e-300) break;
    }
    return L;
}

}  // namespace pivol
