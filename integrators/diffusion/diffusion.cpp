// Single scattering plus a diffusion BSSRDF; see diffusion.h.
#include "integrators/diffusion/diffusion.h"

#include "integrators/path/view_segments.h"

namespace pivol {

DiffusionIntegrator::DiffusionIntegrator(Parameters& p) : m_direct(p), m_bssrdf(p) {}

void DiffusionIntegrator::prepare(const PrepareContext& context) {
    m_scene = &context.scene;
    m_accel = &context.accel;
    m_direct.prepare(context);
    m_bssrdf.prepare(context, m_direct.lights().shadow_method());
}

RGB DiffusionIntegrator::radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const {
    const auto along = [&](const Ray& r, const RayPath& p, SampleStream& s, Scratch& sc) {
        ViewLeg v = m_direct.leg(r, p, s, sc);
        for_each_view_segment(*m_scene, r, p, [&](size_t, const MediumSegment& seg, const RGB& T_view) {
            v.radiance += T_view * m_bssrdf.entry_radiance(r, seg, s, sc);
        });
        return v;
    };
    // Behind a dielectric the exitance leaves through the interface (diffusion_bssrdf.h), seen
    // from the camera's side of it.
    const auto through_interface = [&](const Ray& r, const RayPath& p, SampleStream& s, Scratch& sc) {
        const int region = m_bssrdf.served_region_behind(p);
        if (region < 0) return RGB(0.0);
        return m_bssrdf.radiance_behind(r, p, region, s, sc);
    };
    return trace_through_dielectrics(*m_scene, *m_accel, ray, stream, scratch, along, through_interface);
}

}  // namespace pivol
