// The paper's recursive Monte Carlo ray marcher; see mc_raymarch.h.
#include "integrators/mc_raymarch.h"

#include <sstream>

#include "core/base/sampling.h"
#include "core/base/stop_request.h"
#include "integrators/path/environment_lighting.h"
#include "integrators/path/march_step.h"
#include "integrators/path/specular_chain.h"

namespace pivol {

McRaymarchIntegrator::McRaymarchIntegrator(Parameters& p)
    : m_lights(p),
      m_dx(p.number("dx", 0.0, 0.0, k_infinity,
                    "march step in scene units; 0: the medium region's bounding-box diagonal / 32")),
      m_directions(p.integer("directions_per_step", 4, 1, 1024, "M, directions gathered recursively at each step")),
      m_depth(p.integer("depth", 1, 0, 16, "recursion levels; 0 is single scattering only")),
      m_phase_sampling(
          p.choice("directions", {"uniform", "phase"}, "uniform",
                   "uniform on the sphere with weight 4 pi / M (the paper) or sampled from the phase function") ==
          "phase") {}

void McRaymarchIntegrator::prepare(const PrepareContext& context) {
    const auto& [scene, accel, log] = context;
    m_scene = &scene;
    m_accel = &accel;
    m_lights.prepare(context);
    m_region_dx.clear();
    for (size_t i = 0; i < scene.regions.size(); ++i) {
        if (m_dx > 0.0) check_march_step(scene, int(i), m_dx, "dx");
        m_region_dx.push_back(m_dx > 0.0 ? m_dx : glm::length(scene.regions[i].bounds.extent()) / 32.0);
    }
}

RGB McRaymarchIntegrator::gather(const Vec3& x, int region, const Vec3& dir, int depth_left,
                                 const std::optional<RGB>& albedo, SampleStream& stream, Scratch& scratch) const {
    const PhaseFunction& phase = m_scene->media[m_scene->regions[region].medium].phase();
    const Vec3 w_out = -dir;
    RGB L = m_lights.delta_inscatter(x, region, w_out, stream, scratch);
    if (depth_left <= 0) {
        // No recursion left: the environment still arrives unscattered (one MIS estimate).
        if (!m_scene->environment) return L;
        return L + environment_through_lobe(*m_scene, *m_accel, x, PhaseLobe(phase, dir), m_lights.shadow_method(),
                                            stream, scratch);
    }
    RGB sum;
    for (int j = 0; j < m_directions; ++j) {
        if (m_phase_sampling) {
            sum += march(Ray{x, phase.sample(dir, stream).dir}, depth_left - 1, albedo, stream, scratch);
        } else {
            const Vec3 d = sample_uniform_sphere(stream.next2());
            sum += march(Ray{x, d}, depth_left - 1, albedo, stream, scratch) *
                   (phase.eval(-d, w_out) / uniform_sphere_pdf());
        }
    }
    return L + sum / double(m_directions);
}

RGB McRaymarchIntegrator::march(const Ray& ray, int depth_left, const std::optional<RGB>& albedo, SampleStream& stream,
                                Scratch& scratch) const {
    // Each recursion level leases its own path from the scratch (scratch.h).
    const auto along = [&](const Ray& r, const RayPath& p, SampleStream& s, Scratch& sc) {
        return leg(r, p, depth_left, albedo, s, sc);
    };
    return trace_through_dielectrics(*m_scene, *m_accel, ray, stream, scratch, along);
}

ViewLeg McRaymarchIntegrator::leg(const Ray& ray, const RayPath& path, int depth_left,
                                  const std::optional<RGB>& path_albedo, SampleStream& stream, Scratch& scratch) const {
    RGB L, T_view(1.0);
    std::optional<RGB> albedo = path_albedo;
    for (const MediumSegment& seg : path.segments) {
        const Medium& medium = m_scene->media[m_scene->regions[seg.region].medium];
        if (const std::optional<RGB> entered = entry_albedo(*m_scene, seg)) albedo = entered;
        if (!medium.scatters()) {
            T_view *= exp_neg(optical_depth(medium, ray, seg.t0, seg.t1));
            continue;
        }
        const double dx = m_region_dx[seg.region];
        const int steps = std::max(1, int(std::ceil((seg.t1 - seg.t0) / dx)));
        const double h = (seg.t1 - seg.t0) / steps;
        double t_prev = seg.t0;
        for (int k = 0; k < steps; ++k) {
            poll_stop_request();
            const double t = seg.t0 + (k + stream.next()) * h;  // jittered within step k
            T_view *= exp_neg(optical_depth(medium, ray, t_prev, t));
            t_prev = t;
            if (T_view.max() < 1e-8) return {L, RGB(0.0)};  // nothing further is visible
            const Vec3 x = ray.at(t);
            const RGB sigma_s = medium.unit_for(albedo).sigma_s * medium.density_at(x);
            if (!sigma_s.is_black())
                L += T_view * sigma_s * h * gather(x, seg.region, ray.dir, depth_left, albedo, stream, scratch);
        }
        T_view *= exp_neg(optical_depth(medium, ray, t_prev, seg.t1));
    }
    if (ends_on_dielectric(*m_scene, path)) return {L, T_view};  // the next leg's business
    if (path.surface_shape >= 0) {                               // opaque surfaces: direct lighting only, no recursion
        const OpaqueSurface& surface = *m_scene->shapes[path.surface_shape].opaque();
        const SurfaceView at{path.surface_normal, -ray.dir, path.surface_uv};
        return {L + T_view * surface.reflectance(at) *
                        surface_delta_lighting(*m_scene, *m_accel, path.surface_point(ray), SurfaceLobe(surface, at),
                                               m_lights.shadow_method(), stream, scratch),
                T_view};
    }
    return {L + T_view * m_scene->environment_radiance(ray.dir), T_view};
}

}  // namespace pivol
