// Rays through smooth dielectric interfaces; see specular_chain.h.
#include "integrators/path/specular_chain.h"

#include "core/scene/dielectric.h"
#include "integrators/path/rough_interface.h"

namespace pivol {

namespace {
// Russian roulette on a chain's legs after its first: a leg of transmittance T lets the chain go
// on with probability T (weight 1/T). Unbiased, and a ray caught by total internal reflection in
// an attenuating medium (a direction from inside a sphere beyond the critical angle stays
// beyond it at every bounce) ends after a few legs instead of running to the cap.
bool survives_leg(int crossings, const RGB& T_leg, RGB& beta, SampleStream& stream) {
    const double p = std::min(1.0, T_leg.max());
    if (crossings == 0 || p >= 1.0) return true;
    if (!(stream.next() < p)) return false;
    beta *= 1.0 / p;
    return true;
}

// Marks the first segment of a leg that starts by refraction into `shape` as entering it there
// (at texture coordinates uv).
void mark_refracted_entry(const Scene& scene, int shape, const Vec3& outward_normal, const Vec2& uv, RayPath& path) {
    if (path.segments.empty()) return;
    MediumSegment& first = path.segments.front();
    if (first.t0 > 0.0 || scene.regions[first.region].shape != shape) return;
    first.entry_shape = shape;
    first.entry_normal = outward_normal;
    first.entry_uv = uv;
}
}  // namespace

InterfaceCrossing cross_interface(const Scene& scene, const Ray& ray, const RayPath& path, RGB& beta,
                                  SampleStream& stream) {
    const DielectricMaterial& material = *scene.shapes[path.surface_shape].dielectric();
    if (material.rough()) {
        const RoughInterfaceFrame frame(ray, path);
        const RoughDielectric::Sample s = material.microfacets().sample(frame.wo, stream.next(), stream.next2());
        beta *= s.value;
        const Vec3 dir = frame.to_world(s.wi);
        return {Ray{s.refracted ? path.surface_point_beyond(ray) : path.surface_point(ray), dir}, s.pdf};
    }
    const double eta = path.surface_from_outside ? material.ior : 1.0 / material.ior;  // beyond over here
    const DielectricSample s = sample_dielectric(ray.dir, path.surface_normal, eta, stream.next());
    if (!s.refracted) return {Ray{path.surface_point(ray), s.dir}, 0.0};
    // The radiance here is (n_here / n_beyond)^2 times (1 - F) times the radiance beyond, and
    // 1 - F is the probability of this branch. The factors cancel on a path that enters and leaves.
    beta *= 1.0 / (eta * eta);
    return {Ray{path.surface_point_beyond(ray), s.dir}, 0.0};
}

EnvironmentPath follow_to_environment(const Scene& scene, const SceneAccel& accel, const Ray& ray,
                                      TransmittanceMethod method, SampleStream& stream, Scratch& scratch) {
    const auto lease = scratch.take<RayPath>();
    RayPath& path = *lease;
    EnvironmentPath out{RGB(1.0), ray.dir, false};
    Ray r = ray;
    for (int crossings = 0;; ++crossings) {
        accel.trace(r, k_infinity, path);
        const bool at_interface = ends_on_dielectric(scene, path);
        if (path.surface_shape >= 0 && (!at_interface || crossings == k_max_interface_crossings)) {
            out.throughput = RGB(0.0);  // an opaque surface (or a trapped ray) never reaches the sky
            return out;
        }
        const RGB T_leg = path_transmittance(scene, r, path, method, stream);
        out.throughput *= T_leg;
        if (!at_interface || out.throughput.is_black()) {
            out.dir = r.dir;
            return out;
        }
        if (!survives_leg(crossings, T_leg, out.throughput, stream)) {
            out.throughput = RGB(0.0);
            return out;
        }
        r = cross_interface(scene, r, path, out.throughput, stream).ray;
        out.crossed_interface = true;
        if (out.throughput.is_black()) return out;  // a rough interface's sample that failed
    }
}

RGB trace_through_dielectrics(const Scene& scene, const SceneAccel& accel, const Ray& ray, SampleStream& stream,
                              Scratch& scratch, LegEstimator leg, InterfaceEstimator at_interface) {
    const auto lease = scratch.take<RayPath>();
    RayPath& path = *lease;
    RGB L, beta(1.0);
    Ray r = ray;
    accel.trace(r, k_infinity, path);
    for (int crossings = 0;; ++crossings) {
        const ViewLeg v = leg(r, path, stream, scratch);
        L += beta * v.radiance;
        if (!ends_on_dielectric(scene, path) || crossings == k_max_interface_crossings) return L;
        beta *= v.transmittance;
        if (beta.is_black() || !survives_leg(crossings, v.transmittance, beta, stream)) return L;
        if (path.surface_from_outside) L += beta * at_interface(r, path, stream, scratch);
        if (scene.shapes[path.surface_shape].dielectric()->rough())
            L += beta * rough_interface_delta_lighting(scene, accel, r, path, TransmittanceMethod::ratio_tracking,
                                                       stream, scratch);
        const Vec3 n = path.surface_normal;  // facing the side the ray comes from
        const int shape = path.surface_shape;
        const bool entering = path.surface_from_outside;
        const Vec2 uv = path.surface_uv;
        r = cross_interface(scene, r, path, beta, stream).ray;
        if (beta.is_black()) return L;  // a rough interface's sample that failed
        accel.trace(r, k_infinity, path);
        if (entering && glm::dot(r.dir, n) < 0.0) mark_refracted_entry(scene, shape, n, uv, path);
    }
}

}  // namespace pivol
