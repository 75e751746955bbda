// The "direct" integrator: unscattered light plus single scattering; see direct.h.
#include "integrators/direct/direct.h"

#include <sstream>

#include "core/base/sampling.h"
#include "core/base/stop_request.h"
#include "integrators/path/environment_lighting.h"
#include "integrators/path/march_step.h"

namespace pivol {

DirectIntegrator::DirectIntegrator(Parameters& p, bool environment_samples_parameter)
    : m_lights(p),
      m_scatter_samples(
          p.integer("scatter_samples", 4, 1, 4096, "stratified distance samples per uniform (homogeneous) segment")),
      m_step(p.number("step", 0.0, 0.0, k_infinity, "ray-march step in other (grid) media, scene units; 0: one voxel")),
      m_env_samples(
          environment_samples_parameter
              ? p.integer("env_samples", 1, 0, 4096,
                          "environment estimates per scattering sample, each one direction from the environment's "
                          "distribution and one from the phase function (MIS)")
              : 1) {}

void DirectIntegrator::prepare(const PrepareContext& context) {
    const auto& [scene, accel, log] = context;
    m_scene = &scene;
    m_accel = &accel;
    m_lights.prepare(context);
    if (m_step > 0.0)
        for (size_t i = 0; i < scene.regions.size(); ++i)
            if (!scene.media[scene.regions[i].medium].uniform()) check_march_step(scene, int(i), m_step, "step");
}

RGB DirectIntegrator::in_scattered(const Vec3& x, int region, const Ray& ray, const RGB& env_share,
                                   SampleStream& stream, Scratch& scratch) const {
    const Medium& medium = m_scene->media[m_scene->regions[region].medium];
    const Vec3 w_out = -ray.dir;  // towards the camera
    RGB L = m_lights.delta_inscatter(x, region, w_out, stream, scratch);
    if (m_scene->environment && m_env_samples > 0 && !env_share.is_black()) {
        const PhaseLobe lobe(medium.phase(), ray.dir);
        RGB env;
        for (int i = 0; i < m_env_samples; ++i)
            env += environment_through_lobe(*m_scene, *m_accel, x, lobe, m_lights.shadow_method(), stream, scratch);
        L += env_share * env / double(m_env_samples);
    }
    return L;
}

RGB DirectIntegrator::homogeneous_segment(const Ray& ray, const MediumSegment& seg, const RGB& env_share,
                                          SampleStream& stream, Scratch& scratch) const {
    const Medium& medium = m_scene->media[m_scene->regions[seg.region].medium];
    const Coefficients sigma = medium.unit_for(entry_albedo(*m_scene, seg));  // the density is 1 everywhere
    if (sigma.sigma_s.is_black()) return RGB(0.0);
    const RGB sigma_t = sigma.sigma_t();
    const double length = seg.t1 - seg.t0;
    const double jitter = stream.next();
    RGB L;
    for (int i = 0; i < m_scatter_samples; ++i) {
        // Stratum i of [0,1) picks the channel (first third: red, ...) and the distance.
        const double u = 3.0 * (i + jitter) / m_scatter_samples;
        const int channel = std::min(2, int(u));
        const double t = sample_truncated_exponential(sigma_t[channel], length, u - channel);
        double pdf = 0.0;
        for (int c = 0; c < 3; ++c) pdf += truncated_exponential_pdf(sigma_t[c], length, t) / 3.0;
        const RGB T_view = exp_neg(sigma_t * t);
        L += T_view * sigma.sigma_s * in_scattered(ray.at(seg.t0 + t), seg.region, ray, env_share, stream, scratch) /
             pdf;
    }
    return L / double(m_scatter_samples);
}

RGB DirectIntegrator::marched_segment(const Ray& ray, const MediumSegment& seg, const RGB& env_share,
                                      SampleStream& stream, Scratch& scratch) const {
    const Medium& medium = m_scene->media[m_scene->regions[seg.region].medium];
    const Coefficients& unit = medium.unit();
    if (unit.sigma_s.is_black()) return RGB(0.0);
    const double cell_t = medium.density().cell_length_along(ray.dir);  // one voxel along the ray
    const double dt = m_step > 0.0 ? m_step : cell_t;
    const double jitter = stream.next();
    const RGB sigma_t_unit = unit.sigma_t();
    double tau_density = 0.0;  // optical depth per unit sigma_t_unit, from seg.t0
    double t_prev = seg.t0, density_prev = 0.0;
    RGB L;
    medium.density().for_each_majorant(ray, seg.t0, seg.t1, [&](const MajorantSegment& maj, DensityAlongRay density) {
        if (maj.max_density <= 0.0) {  // empty cell: no scattering, no extinction
            t_prev = maj.t1;
            density_prev = 0.0;
            return true;
        }
        for (double k = std::ceil((maj.t0 - seg.t0) / dt - jitter);; k += 1.0) {
            const double t = seg.t0 + (k + jitter) * dt;
            if (t >= maj.t1) break;
            if (t < maj.t0) continue;
            poll_stop_request();
            const double rho = density(t);
            tau_density += 0.5 * (density_prev + rho) * (t - t_prev);  // trapezoid
            t_prev = t;
            density_prev = rho;
            if (rho <= 0.0) continue;
            const RGB T_view = exp_neg(sigma_t_unit * tau_density);
            if (T_view.max() < 1e-12) return false;  // nothing further can be seen
            L += T_view * unit.sigma_s * (rho * dt) *
                 in_scattered(ray.at(t), seg.region, ray, env_share, stream, scratch);
        }
        return true;
    });
    return L;
}

RGB DirectIntegrator::surface_radiance(const Ray& ray, const RayPath& path, SampleStream& stream,
                                       Scratch& scratch) const {
    const OpaqueSurface& surface = *m_scene->shapes[path.surface_shape].opaque();
    const SurfaceView at{path.surface_normal, -ray.dir, path.surface_uv};
    const SurfaceLobe lobe(surface, at);
    const Vec3 p = path.surface_point(ray);
    RGB L = surface_delta_lighting(*m_scene, *m_accel, p, lobe, m_lights.shadow_method(), stream, scratch);
    // f cos integrated against the environment: the reflectance times the lobe's average.
    if (m_scene->environment)
        L += environment_through_lobe(*m_scene, *m_accel, p, lobe, m_lights.shadow_method(), stream, scratch);
    return surface.reflectance(at) * L;
}

RGB DirectIntegrator::radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const {
    const auto along = [&](const Ray& r, const RayPath& p, SampleStream& s, Scratch& sc) { return leg(r, p, s, sc); };
    return trace_through_dielectrics(*m_scene, *m_accel, ray, stream, scratch, along);
}

ViewLeg DirectIntegrator::leg(const Ray& ray, const RayPath& path, SampleStream& stream, Scratch& scratch,
                              const CacheLineVector<RGB>& environment_share) const {
    RGB L, T_view(1.0);
    for (size_t i = 0; i < path.segments.size(); ++i) {
        const MediumSegment& seg = path.segments[i];
        const Medium& medium = m_scene->media[m_scene->regions[seg.region].medium];
        const RGB env_share = environment_share.empty() ? RGB(1.0) : environment_share[i];
        // A uniform medium has closed-form free flights: a deliberate fast path.
        const RGB L_seg = medium.uniform() ? homogeneous_segment(ray, seg, env_share, stream, scratch)
                                           : marched_segment(ray, seg, env_share, stream, scratch);
        L += T_view * L_seg;
        T_view *= exp_neg(optical_depth(medium, ray, seg.t0, seg.t1));
        if (T_view.max() < 1e-300) return {L, RGB(0.0)};
    }
    if (ends_on_dielectric(*m_scene, path)) return {L, T_view};  // what lies beyond is the next leg's
    if (path.surface_shape >= 0) return {L + T_view * surface_radiance(ray, path, stream, scratch), T_view};
    return {L + T_view * m_scene->environment_radiance(ray.dir), T_view};  // eq. 15: background seen through the media
}

}  // namespace pivol
