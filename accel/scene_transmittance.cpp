// Whole-scene transmittance and light cache construction.
#include "accel/scene_transmittance.h"

namespace pivol {

RGB scene_optical_depth(const Scene& scene, const SceneAccel& accel, const Ray& ray, double t_max) {
    thread_local RayPath path;
    accel.trace(ray, t_max, path);
    if (path.surface_shape >= 0) return RGB(k_infinity);
    RGB tau;
    for (const MediumSegment& s : path.segments)
        tau += optical_depth(scene.media[scene.regions[s.region].medium], ray, s.t0, s.t1);
    return tau;
}

RGB scene_transmittance(const Scene& scene, const SceneAccel& accel, const Ray& ray, double t_max,
                        TransmittanceMethod method, SampleStream& stream) {
    thread_local RayPath path;
    accel.trace(ray, t_max, path);
    if (path.surface_shape >= 0) return RGB(0.0);
    RGB tr(1.0);
    for (const MediumSegment& s : path.segments) {
        tr *= segment_transmittance(scene.media[scene.regions[s.region].medium], ray, s.t0, s.t1, method, stream);
        if (tr.is_black()) break;
    }
    return tr;
}

namespace {
// Optical depth towards the light at a cache node. Nodes outside the region on its lit side
// would all read 0, putting a kink at the surface exactly where single scattering happens
// (within a mean free path, often far less than a node spacing). There the depth is
// continued linearly to negative values, -sigma_t(entry) * (distance to the surface away
// from the light), so that trilinear interpolation is exact across a flat lit surface of a
// homogeneous medium; lookups clamp at 0. Only nodes within `reach` of the surface (along
// the light direction) are continued: farther ones, near the terminator, would extrapolate
// over long grazing distances into large negative depths and light up shadowed cells.
RGB signed_optical_depth(const Scene& scene, const SceneAccel& accel, const Light& light, int region, const Vec3& p,
                         double reach) {
    const LightArrival a = light.arrival(p);
    if (a.distance == 0.0) return RGB(0.0);
    const RGB tau = scene_optical_depth(scene, accel, Ray{p, a.to_light}, a.distance);
    if (tau.max() > 0.0) return tau;
    thread_local RayPath path;
    const Ray away{p, -a.to_light};
    accel.trace(away, k_infinity, path);
    for (const MediumSegment& s : path.segments) {
        if (s.t0 <= 0.0) return tau;  // p is inside a medium that does not attenuate: keep 0
        if (s.region != region) continue;
        if (s.t0 > reach) return tau;
        const RGB sigma_t = scene.media[scene.regions[region].medium].at(away.at(s.t0 + 1e-9 * (1.0 + s.t0))).sigma_t();
        return sigma_t * (-s.t0);
    }
    return tau;
}
}  // namespace

int automatic_cache_resolution(const Scene& scene, int region) {
    const Medium& m = scene.media[scene.regions[region].medium];
    if (const GridMedium* g = m.grid()) {
        const glm::ivec3 d = g->density->dims();
        return std::clamp(std::max({d.x, d.y, d.z}), 8, 64);
    }
    return 64;
}

LightCaches::LightCaches(const Scene& scene, const SceneAccel& accel, int resolution, const std::vector<bool>& wanted)
    : m_regions(scene.regions.size()), m_caches(scene.lights.size() * scene.regions.size()) {
    for (size_t l = 0; l < scene.lights.size(); ++l)
        for (size_t r = 0; r < m_regions; ++r) {
            if (!wanted[r] || !scene.media[scene.regions[r].medium].scatters()) continue;
            const Light& light = scene.lights[l];
            const int res = resolution > 0 ? resolution : automatic_cache_resolution(scene, int(r));
            const double reach = 6.0 * max_component(scene.regions[r].bounds.extent()) / std::max(res - 1, 1);
            auto tau = [&](const Vec3& p) { return signed_optical_depth(scene, accel, light, int(r), p, reach); };
            m_caches[l * m_regions + r] = std::make_unique<LightCache>(scene.regions[r].bounds, res, tau);
        }
}

size_t LightCaches::memory_bytes() const {
    size_t b = 0;
    for (const auto& c : m_caches) b += c ? c->memory_bytes() : 0;
    return b;
}
double LightCaches::build_seconds() const {
    double s = 0;
    for (const auto& c : m_caches) s += c ? c->build_seconds() : 0;
    return s;
}
int LightCaches::count() const {
    int n = 0;
    for (const auto& c : m_caches) n += c != nullptr;
    return n;
}
glm::ivec3 LightCaches::first_resolution() const {
    for (const auto& c : m_caches)
        if (c) return c->resolution();
    return glm::ivec3(0);
}

}  // namespace pivol
