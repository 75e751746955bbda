// Light cache construction for a whole scene.
#include "integrators/light_cache/light_caches.h"

#include "core/base/memory_budget.h"

namespace pivol {

namespace {
// The first segment of `region` along the ray, or nullptr.
const MediumSegment* first_segment_of(const RayPath& path, int region) {
    for (const MediumSegment& s : path.segments)
        if (s.region == region) return &s;
    return nullptr;
}

// Optical depth towards the light at a cache node. Inside the region it is the true depth.
// Outside, the true depth has a kink at the boundary (0 on the lit side, flat on the shadow
// side), right where single scattering happens: within a mean free path of the surface, often
// far less than a node spacing. So nodes outside within `reach` of the region's boundary
// along the light direction hold the depth continued linearly from the nearer boundary
// point b, tau(b) -/+ sigma_t(b) * |p - b| (negative on the lit side), which makes trilinear
// interpolation exact across flat faces of a homogeneous medium; lookups clamp at 0.
RGB signed_optical_depth(const Scene& scene, const SceneAccel& accel, const Light& light, int region, const Vec3& p,
                         double reach, Scratch& scratch) {
    const LightArrival a = light.arrival(p);
    if (a.distance == 0.0) return RGB(0.0);
    const auto toward_lease = scratch.take<RayPath>(), away_lease = scratch.take<RayPath>();
    RayPath &toward = *toward_lease, &away = *away_lease;
    const Ray to_light{p, a.to_light}, from_light{p, -a.to_light};
    accel.trace(to_light, a.distance, toward);
    const RGB tau = path_optical_depth(scene, to_light, toward);
    const MediumSegment* ahead = first_segment_of(toward, region);
    if (ahead && ahead->t0 <= 0.0) return tau;  // inside the region
    accel.trace(from_light, k_infinity, away);
    const MediumSegment* behind = first_segment_of(away, region);
    const double s_ahead = ahead ? ahead->t0 : k_infinity, s_behind = behind ? behind->t0 : k_infinity;
    const Medium& medium = scene.media[scene.regions[region].medium];
    auto sigma_t_just_inside = [&](const Ray& ray, double t) {
        return medium.at(ray.at(t + 1e-9 * (1.0 + t))).sigma_t();
    };
    if (s_ahead <= s_behind && s_ahead <= reach) return tau + sigma_t_just_inside(to_light, s_ahead) * s_ahead;
    if (s_behind < s_ahead && s_behind <= reach) return tau - sigma_t_just_inside(from_light, s_behind) * s_behind;
    return tau;
}
}  // namespace

int automatic_cache_resolution(const Scene& scene, int region) {
    const int detail = scene.media[scene.regions[region].medium].density().detail_resolution();
    return detail > 0 ? std::clamp(detail, 8, 64) : 64;
}

LightCaches::LightCaches(const Scene& scene, const SceneAccel& accel, int resolution, const std::vector<bool>& wanted)
    : m_regions(scene.regions.size()), m_caches(scene.lights.size() * scene.regions.size()) {
    struct Planned {
        size_t light, region;
        int resolution;
    };
    std::vector<Planned> plan;
    uint64_t bytes = 0;
    for (size_t l = 0; l < scene.lights.size(); ++l)
        for (size_t r = 0; r < m_regions; ++r) {
            if (!wanted[r] || !scene.media[scene.regions[r].medium].scatters()) continue;
            plan.push_back({l, r, resolution > 0 ? resolution : automatic_cache_resolution(scene, int(r))});
            bytes += LightCache::estimate_bytes(scene.regions[r].bounds, plan.back().resolution);
        }
    check_memory(scene.file + ": /integrator/light_cache_resolution: " + std::to_string(plan.size()) +
                     " light cache(s) (one per light and scattering region)",
                 bytes);
    for (const Planned& p : plan) {
        const Light& light = *scene.lights[p.light];
        const double reach =
            6.0 * max_component(scene.regions[p.region].bounds.extent()) / std::max(p.resolution - 1, 1);
        auto tau = [&](const Vec3& x, Scratch& scratch) {
            return signed_optical_depth(scene, accel, light, int(p.region), x, reach, scratch);
        };
        m_caches[p.light * m_regions + p.region] =
            std::make_unique<LightCache>(scene.regions[p.region].bounds, p.resolution, tau);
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
