// Next-event estimation at rough dielectric interfaces; see rough_interface.h.
#include "integrators/path/rough_interface.h"

#include "core/base/sampling.h"

namespace pivol {

namespace {

// Where a ray leaving the surface along `dir` starts: on the side the ray came from, or beyond.
Vec3 leaving_point(const Ray& ray, const RayPath& path, const Vec3& dir) {
    return glm::dot(dir, path.surface_normal) > 0.0 ? path.surface_point(ray) : path.surface_point_beyond(ray);
}

}  // namespace

RoughInterfaceFrame::RoughInterfaceFrame(const Ray& ray, const RayPath& path)
    : frame(Frame::from_normal(path.surface_from_outside ? path.surface_normal : -path.surface_normal)),
      wo(frame.to_local(-ray.dir)) {}

RGB rough_interface_delta_lighting(const Scene& scene, const SceneAccel& accel, const Ray& ray, const RayPath& path,
                                   TransmittanceMethod method, SampleStream& stream, Scratch& scratch,
                                   FunctionRef<double(size_t light)> weight) {
    const RoughInterfaceFrame frame(ray, path);
    const RoughDielectric bsdf = scene.shapes[path.surface_shape].dielectric()->microfacets();
    const Vec3 hit = ray.at(path.surface_t);
    RGB L;
    for (size_t j = 0; j < scene.lights.size(); ++j) {
        const LightArrival a = scene.lights[j]->arrival(hit);
        const double w = weight(j);
        if (a.irradiance.is_black() || !(w > 0.0)) continue;
        const Vec3 wi = frame.to_local(a.to_light);
        const double f = bsdf.eval(frame.wo, wi);
        if (!(f > 0.0)) continue;
        L += a.irradiance * (w * f * std::abs(wi.z)) *
             scene_transmittance(scene, accel, Ray{leaving_point(ray, path, a.to_light), a.to_light}, a.distance,
                                 method, stream, scratch);
    }
    return L;
}

RGB rough_interface_environment_half(const Scene& scene, const SceneAccel& accel, const Ray& ray, const RayPath& path,
                                     TransmittanceMethod method, SampleStream& stream, Scratch& scratch) {
    if (!scene.environment) return RGB(0.0);
    const RoughInterfaceFrame frame(ray, path);
    const RoughDielectric bsdf = scene.shapes[path.surface_shape].dielectric()->microfacets();
    const EnvironmentSample s = scene.environment->sample(stream.next2());
    if (!(s.pdf > 0.0) || s.radiance.is_black()) return RGB(0.0);
    const Vec3 wi = frame.to_local(s.dir);
    const double f = bsdf.eval(frame.wo, wi), pdf = bsdf.pdf(frame.wo, wi);
    if (!(f > 0.0) || !(pdf > 0.0)) return RGB(0.0);
    const RGB T = scene_transmittance(scene, accel, Ray{leaving_point(ray, path, s.dir), s.dir}, k_infinity, method,
                                      stream, scratch);
    return s.radiance * T * (f * std::abs(wi.z) * balance_heuristic(s.pdf, pdf) / s.pdf);
}

}  // namespace pivol
