// Reduced (similarity-relation) unscattered light inside a diffusing object; see reduced_light.h.
#include "integrators/diffusion/reduced_light.h"

#include "accel/scene_transmittance.h"
#include "core/base/sampling.h"
#include "core/media/transmittance.h"
#include "core/scene/dielectric.h"
#include "integrators/path/manifold_nee.h"

namespace pivol {

namespace {

// Whether the traced ray starts in the region.
bool starts_in(const RayPath& path, int region) {
    return !path.segments.empty() && path.segments.front().region == region && path.segments.front().t0 == 0.0;
}

// The optical depth along the traced ray: the region's own medium by its reduced coefficient,
// every other medium by its own.
RGB reduced_depth(const Scene& scene, int region, const RGB& sigma_t_reduced, const Ray& ray, const RayPath& path) {
    RGB tau;
    for (const MediumSegment& seg : path.segments)
        tau += seg.region == region ? sigma_t_reduced * (seg.t1 - seg.t0)
                                    : optical_depth(scene.media[scene.regions[seg.region].medium], ray, seg.t0, seg.t1);
    return tau;
}

// How much of the traced ray lies in the region.
double length_inside(const RayPath& path, int region) {
    double length = 0.0;
    for (const MediumSegment& seg : path.segments)
        if (seg.region == region) length += seg.t1 - seg.t0;
    return length;
}

// Transmittance of the light reaching the origin as reduced_depth counts it; opaque surfaces
// block. `inside` says whether the origin lies in the region, `length` how much of the ray does.
RGB reduced_transmittance(const Scene& scene, const SceneAccel& accel, int region, const RGB& sigma_t_reduced,
                          const Ray& ray, double t_max, bool& inside, double& length, Scratch& scratch) {
    const auto lease = scratch.take<RayPath>();
    RayPath& path = *lease;
    accel.trace(ray, t_max, path);
    inside = starts_in(path, region);
    length = length_inside(path, region);
    if (!inside || path.surface_t < t_max) return RGB(0.0);
    return exp_neg(reduced_depth(scene, region, sigma_t_reduced, ray, path));
}

// E e^{tau} per channel, as exp(log E + tau): MNEE's E holds e^{-sigma_t t}, which may be far
// smaller than e^{tau} is large.
RGB exp_restored(const RGB& E, const RGB& tau) {
    RGB out;
    for (int c = 0; c < 3; ++c) out[c] = E[c] > 0.0 ? std::exp(std::log(E[c]) + tau[c]) : 0.0;
    return out;
}

}  // namespace

ReducedLight::ReducedLight(const Scene& scene, const SceneAccel& accel, int region)
    : m_scene(scene), m_accel(accel), m_region(region), m_shape(scene.regions[region].shape) {
    const Medium& medium = scene.media[scene.regions[region].medium];
    const Coefficients& sigma = medium.unit();
    const RGB sigma_s_reduced = medium.reduced_sigma_s();
    m_sigma_t_reduced = sigma.sigma_a + sigma_s_reduced;
    m_sigma_removed = sigma.sigma_s - sigma_s_reduced;
    m_boundary = region_boundary(scene, region);
}

bool ReducedLight::visit(const Vec3& p, int sky_directions, SampleStream& stream, Scratch& scratch,
                         ReducedArrivalVisitor visit) const {
    return m_boundary.index_matched() ? visit_index_matched(p, sky_directions, stream, scratch, visit)
                                      : visit_refracted(p, sky_directions, stream, scratch, visit);
}

RGB ReducedLight::fluence(const Vec3& p, int sky_directions, SampleStream& stream, Scratch& scratch,
                          bool& inside) const {
    RGB E;
    bool any = false;
    inside = visit(p, sky_directions, stream, scratch, [&](const RGB& e, const Vec3&, double, int) {
        E += e;
        any = true;
    });
    inside = inside && any;
    return inside ? E : RGB(0.0);
}

bool ReducedLight::visit_index_matched(const Vec3& p, int sky_directions, SampleStream& stream, Scratch& scratch,
                                       ReducedArrivalVisitor visit) const {
    bool inside = true;
    double length = 0.0;
    for (size_t j = 0; j < m_scene.lights.size(); ++j) {
        const LightArrival a = m_scene.lights[j]->arrival(p);
        if (a.distance == 0.0) continue;
        const RGB T = reduced_transmittance(m_scene, m_accel, m_region, m_sigma_t_reduced, Ray{p, a.to_light},
                                            a.distance, inside, length, scratch);
        if (!inside) return false;
        visit(a.irradiance * T, a.to_light, length, int(j));
    }
    if (!m_scene.environment) return true;
    for (int d = 0; d < sky_directions; ++d) {  // importance-sampled by the environment
        const EnvironmentSample w = m_scene.environment->sample(stream.next2());
        if (!(w.pdf > 0.0)) continue;
        const RGB T = reduced_transmittance(m_scene, m_accel, m_region, m_sigma_t_reduced, Ray{p, w.dir}, k_infinity,
                                            inside, length, scratch);
        if (!inside) return false;
        visit(w.radiance * T / (w.pdf * sky_directions), w.dir, length, -1);
    }
    return true;
}

// Delta lights by manifold NEE, whose irradiance holds the inside leg's e^{-sigma_t t}: restored
// by e^{g sigma_s t}, which leaves the reduced e^{-sigma'_t t}. The environment: uniform
// directions inside, refracted out where they meet the boundary (see environment_inside).
bool ReducedLight::visit_refracted(const Vec3& p, int sky_directions, SampleStream& stream, Scratch& scratch,
                                   ReducedArrivalVisitor visit) const {
    const auto lease = scratch.take<RayPath>();
    RayPath& path = *lease;
    const ManifoldNee mnee(m_scene, m_accel);
    for (size_t j = 0; j < m_scene.lights.size(); ++j) {
        const LightArrival a = mnee.arrival(p, *m_scene.lights[j], stream, scratch);
        m_accel.trace(Ray{p, a.to_light}, k_infinity, path);
        if (!starts_in(path, m_region)) return false;
        const double length = length_inside(path, m_region);
        visit(exp_restored(a.irradiance, m_sigma_removed * length), a.to_light, length, int(j));
    }
    if (!m_scene.environment) return true;
    for (int d = 0; d < sky_directions; ++d) {
        const Ray ray{p, sample_uniform_sphere(stream.next2())};
        m_accel.trace(ray, k_infinity, path);
        if (!starts_in(path, m_region)) return false;
        visit(environment_inside(ray, path, stream, scratch) / (uniform_sphere_pdf() * sky_directions), ray.dir,
              length_inside(path, m_region), -1);
    }
    return true;
}

// The sky's radiance arriving at the ray's origin inside from along -ray.dir, attenuated as
// reduced_depth counts it: where the ray meets the region's own boundary, it refracts out with
// probability 1 - F (the Fresnel weight over its probability is 1) and carries eta^2 times the
// radiance outside (radiance over n^2 is conserved); internally reflected, it is dropped (light
// reaching the point after internal reflections is left out), as is any other surface first.
RGB ReducedLight::environment_inside(const Ray& ray, const RayPath& path, SampleStream& stream,
                                     Scratch& scratch) const {
    if (path.surface_shape != m_shape || path.surface_from_outside) return RGB(0.0);
    const DielectricSample out = sample_dielectric(ray.dir, path.surface_normal, 1.0 / m_boundary.eta, stream.next());
    if (!out.refracted) return RGB(0.0);
    const Ray escape{path.surface_point_beyond(ray), out.dir};
    const RGB T_outside =
        scene_transmittance(m_scene, m_accel, escape, k_infinity, TransmittanceMethod::quadrature, stream, scratch);
    return m_scene.environment->radiance(out.dir) * T_outside *
           exp_neg(reduced_depth(m_scene, m_region, m_sigma_t_reduced, ray, path)) * (m_boundary.eta * m_boundary.eta);
}

}  // namespace pivol
