// Embree 3 scene construction and boundary-crossing queries.
#include "accel/scene_accel.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <stdexcept>

#include "accel/surface_distance.h"
#include "core/base/stats.h"

namespace pivol {

namespace {

// Embree reports errors through a device callback, which must not throw: remember the first
// message and raise it after the call that caused it.
struct EmbreeError {
    std::mutex mutex;
    std::string message;
};
void on_embree_error(void* user, RTCError, const char* str) {
    auto* err = static_cast<EmbreeError*>(user);
    std::lock_guard lock(err->mutex);
    if (err->message.empty()) err->message = str ? str : "unknown Embree error";
}

struct SphereData {
    Vec3 center;  // relative to the scene's offset, like everything Embree sees
    double radius;
};

// What a query passes to the sphere callback beside Embree's float ray: the ray in double
// (relative to the scene's offset) and, back, the exact distance and normal of its hit, so
// spheres lose no precision to float however far from the origin they are.
struct QueryContext {
    RTCIntersectContext embree;  // first, so Embree's context pointer is this struct's
    Vec3 origin, dir;
    double sphere_t = 0.0;
    Vec3 sphere_normal{0.0};
};

// Exact ray-sphere intersection for Embree user geometry. The discriminant is formed from the
// ray's closest approach (Haines et al., Ray Tracing Gems ch. 7), which keeps precision for
// rays far from small spheres; the nearest root inside (tnear, tfar) is reported with the
// outward normal.
void sphere_bounds(const RTCBoundsFunctionArguments* args) {
    const auto* s = static_cast<const SphereData*>(args->geometryUserPtr);
    RTCBounds* b = args->bounds_o;
    const float pad = float(s->radius * 1e-6);
    b->lower_x = float(s->center.x - s->radius) - pad;
    b->lower_y = float(s->center.y - s->radius) - pad;
    b->lower_z = float(s->center.z - s->radius) - pad;
    b->upper_x = float(s->center.x + s->radius) + pad;
    b->upper_y = float(s->center.y + s->radius) + pad;
    b->upper_z = float(s->center.z + s->radius) + pad;
}

void sphere_intersect(const RTCIntersectFunctionNArguments* args) {
    if (!args->valid[0]) return;
    const auto* s = static_cast<const SphereData*>(args->geometryUserPtr);
    auto* query = reinterpret_cast<QueryContext*>(args->context);
    RTCRayHit* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);  // N == 1: we only call rtcIntersect1
    RTCRay& ray = rh->ray;
    const Vec3 o = query->origin, d = query->dir;  // d is a unit vector
    const Vec3 oc = o - s->center;
    const double b = glm::dot(oc, d);
    const Vec3 f = oc - b * d;
    const double disc = s->radius * s->radius - glm::dot(f, f);
    if (disc < 0.0) return;
    const double c = glm::dot(oc, oc) - s->radius * s->radius;
    const double q = -b - std::copysign(std::sqrt(disc), b);
    double t0 = q != 0.0 ? c / q : 0.0, t1 = q;
    if (t0 > t1) std::swap(t0, t1);
    for (double t : {t0, t1}) {
        if (t > ray.tnear && t < ray.tfar) {
            const Vec3 n = (o + t * d - s->center) / s->radius;
            query->sphere_t = t;
            query->sphere_normal = n;
            ray.tfar = float(t);
            rh->hit.Ng_x = float(n.x);
            rh->hit.Ng_y = float(n.y);
            rh->hit.Ng_z = float(n.z);
            rh->hit.u = rh->hit.v = 0.0f;
            rh->hit.primID = args->primID;
            rh->hit.geomID = args->geomID;
            rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            return;
        }
    }
}

}  // namespace

struct SceneAccel::EmbreeState {
    EmbreeError error;
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<SphereData> spheres;  // stable storage: Embree keeps pointers into it
    // Embree works in float relative to the centre of the shapes' bounds: a scene far from the
    // world origin keeps the precision it would have at the origin.
    Vec3 offset{0.0};
    std::vector<int> shape_of_geometry;

    ~EmbreeState() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
    void check(const char* what) {
        std::lock_guard lock(error.mutex);
        if (!error.message.empty()) throw std::runtime_error(std::string("Embree: ") + what + ": " + error.message);
    }
};

SceneAccel::SceneAccel(const Scene& scene) : m_scene(scene), m_region_of_shape(scene.shapes.size(), -1) {
    for (size_t r = 0; r < scene.regions.size(); ++r) {
        if (scene.regions[r].shape >= 0)
            m_region_of_shape[scene.regions[r].shape] = int(r);
        else
            m_standalone_regions.push_back(int(r));
    }
    if (scene.shapes.empty()) return;  // a scene without shapes pays for no BVH
    const auto start = std::chrono::steady_clock::now();
    m_embree = std::make_unique<EmbreeState>();
    EmbreeState& e = *m_embree;
    e.device = rtcNewDevice(nullptr);
    if (!e.device) throw std::runtime_error("Embree: cannot create a device");
    rtcSetDeviceErrorFunction(e.device, on_embree_error, &e.error);
    e.scene = rtcNewScene(e.device);
    // Robust mode: watertight triangle tests, so rays through shared edges and vertices
    // cannot slip between two triangles of a closed mesh.
    rtcSetSceneFlags(e.scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(e.scene, RTC_BUILD_QUALITY_HIGH);
    e.spheres.reserve(scene.shapes.size());
    Bounds3 all;
    for (const Shape& sh : scene.shapes) all.expand(sh.bounds);
    e.offset = all.center();
    for (size_t i = 0; i < scene.shapes.size(); ++i) {
        const Shape& sh = scene.shapes[i];
        RTCGeometry geom;
        if (sh.type == ShapeType::sphere) {
            e.spheres.push_back({sh.center - e.offset, sh.radius});
            geom = rtcNewGeometry(e.device, RTC_GEOMETRY_TYPE_USER);
            rtcSetGeometryUserPrimitiveCount(geom, 1);
            rtcSetGeometryUserData(geom, &e.spheres.back());
            rtcSetGeometryBoundsFunction(geom, sphere_bounds, nullptr);
            rtcSetGeometryIntersectFunction(geom, sphere_intersect);
        } else {
            geom = rtcNewGeometry(e.device, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                  3 * sizeof(float), sh.mesh.positions.size()));
            auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                       3 * sizeof(unsigned), sh.mesh.triangles.size()));
            e.check("allocating mesh buffers");
            for (size_t k = 0; k < sh.mesh.positions.size(); ++k)
                for (int a = 0; a < 3; ++a) v[3 * k + a] = float(sh.mesh.positions[k][a] - e.offset[a]);
            for (size_t k = 0; k < sh.mesh.triangles.size(); ++k)
                for (int a = 0; a < 3; ++a) idx[3 * k + a] = sh.mesh.triangles[k][a];
            m_triangles += sh.mesh.triangles.size();
        }
        rtcCommitGeometry(geom);
        const unsigned id = rtcAttachGeometry(e.scene, geom);
        rtcReleaseGeometry(geom);  // the scene holds its own reference
        if (e.shape_of_geometry.size() <= id) e.shape_of_geometry.resize(id + 1, -1);
        e.shape_of_geometry[id] = int(i);
    }
    rtcCommitScene(e.scene);
    e.check("building the scene");
    m_build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

SceneAccel::~SceneAccel() = default;

void SceneAccel::collect_crossings(const Ray& ray, CacheLineVector<Crossing>& out, int stop_at) const {
    out.clear();
    for (int r : m_standalone_regions) {
        double t0, t1;
        if (!m_scene.media[m_scene.regions[r].medium].density().own_bounds_interval(ray, t0, t1) || t1 <= 0.0) continue;
        if (t0 > 0.0) out.push_back({t0, r, -1, true, Vec3(0.0)});
        out.push_back({t1, r, -1, false, Vec3(0.0)});
    }
    if (!m_embree) return;
    QueryContext query;
    query.origin = ray.origin - m_embree->offset;
    query.dir = ray.dir;
    const double scale = max_abs_component(query.origin) + 1.0;
    double t_near = 0.0;
    for (int i = 0; i < k_max_crossings_per_ray; ++i) {
        rtcInitIntersectContext(&query.embree);
        RTCRayHit rh;
        rh.ray.org_x = float(query.origin.x);
        rh.ray.org_y = float(query.origin.y);
        rh.ray.org_z = float(query.origin.z);
        rh.ray.dir_x = float(ray.dir.x);
        rh.ray.dir_y = float(ray.dir.y);
        rh.ray.dir_z = float(ray.dir.z);
        rh.ray.tnear = float(t_near);
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.mask = ~0u;
        rh.ray.flags = 0;
        rh.ray.time = 0.0f;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(m_embree->scene, &query.embree, &rh);
        ++thread_counters().rays;
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return;
        const int shape = m_embree->shape_of_geometry[rh.hit.geomID];
        const Shape& sh = m_scene.shapes[shape];
        Vec3 n;
        double t = rh.ray.tfar;
        if (sh.type == ShapeType::sphere) {
            n = query.sphere_normal;
            t = query.sphere_t;
        } else {  // our own winding (outward after prepare_medium_boundary), not Embree's convention
            const glm::uvec3 tri = sh.mesh.triangles[rh.hit.primID];
            n = glm::cross(sh.mesh.positions[tri.y] - sh.mesh.positions[tri.x],
                           sh.mesh.positions[tri.z] - sh.mesh.positions[tri.x]);
        }
        const double len = glm::length(n);
        if (len > 0.0) {
            n /= len;
            out.push_back(
                {t, m_region_of_shape[shape], shape, glm::dot(n, ray.dir) < 0.0, n, rh.hit.primID, rh.hit.u, rh.hit.v});
            if (shape == stop_at && t > 0.0) return;
        }
        // Keep going past opaque surfaces too: an exit beyond one still tells that the
        // origin is inside a medium (a diffuse object inside fog).
        // Step past this hit by a few float ulps of the coordinates involved.
        t_near = t + 4e-7 * (scale + t);
    }
    // Too many crossings (a pathological mesh): report what we have; the caller marks it.
    out.push_back({k_infinity, -2, -1, false, Vec3(0.0)});
}

namespace {
// The nearest surface distance found so far by a point query, in world units.
struct ClearanceSearch {
    const Scene* scene;
    const std::vector<int>* shape_of_geometry;
    const std::vector<int>* region_of_shape;
    Vec3 p;             // world
    double local_size;  // max |coordinate| of p in Embree's frame
    double nearest;
    std::optional<Vec3> point;  // where `nearest` was found, when a primitive set it
    // The search radius for a nearest distance d: d plus what Embree's float coordinates (of
    // points within d of p) may be off by, so that no primitive nearer than d is culled.
    float radius(double d) const { return float(d + 1e-5 * (local_size + d)); }
};

bool clearance_candidate(RTCPointQueryFunctionArguments* args) {
    auto* search = static_cast<ClearanceSearch*>(args->userPtr);
    const int shape = (*search->shape_of_geometry)[args->geomID];
    const Shape& sh = search->scene->shapes[shape];
    // A shape of index 1 without interior is no boundary at all (SceneAccel::trace ignores it).
    if ((*search->region_of_shape)[shape] < 0 && sh.index_matched()) return false;
    Vec3 q;
    if (sh.type == ShapeType::sphere) {
        q = closest_point_on_sphere_surface(search->p, sh.center, sh.radius);
    } else {
        const glm::uvec3 tri = sh.mesh.triangles[args->primID];
        q = closest_point_on_triangle(search->p, sh.mesh.positions[tri.x], sh.mesh.positions[tri.y],
                                      sh.mesh.positions[tri.z]);
    }
    const double d = glm::length(search->p - q);
    if (!(d < search->nearest)) return false;
    search->nearest = d;
    search->point = q;
    args->query->radius = search->radius(d);
    return true;
}
}  // namespace

SceneAccel::NearestSurface SceneAccel::nearest_surface(const Vec3& p, double cap) const {
    double nearest = cap;
    for (int r : m_standalone_regions) {
        const std::optional<Bounds3> box = m_scene.media[m_scene.regions[r].medium].density().own_bounds();
        if (!box) continue;
        // The world box holds the (possibly rotated) grid box: from outside it is a lower bound.
        const bool inside = glm::all(glm::greaterThanEqual(p, box->lo)) && glm::all(glm::lessThanEqual(p, box->hi));
        nearest = std::min(nearest, inside ? 0.0 : distance_to_box_surface(p, *box));
    }
    if (!m_embree || !(nearest > 0.0)) return {nearest, std::nullopt};
    const Vec3 local = p - m_embree->offset;
    ClearanceSearch search{
        &m_scene, &m_embree->shape_of_geometry, &m_region_of_shape, p, max_abs_component(local), nearest, std::nullopt};
    RTCPointQuery query;
    query.x = float(local.x);
    query.y = float(local.y);
    query.z = float(local.z);
    query.time = 0.0f;
    query.radius = std::isfinite(nearest) ? search.radius(nearest) : std::numeric_limits<float>::infinity();
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(m_embree->scene, &query, &context, clearance_candidate, &search);
    ++thread_counters().point_queries;
    if (!std::isfinite(search.nearest)) return {search.nearest, std::nullopt};  // no surface at all
    // Rays meet Embree's float copy of the surfaces, which may be nearer by as much.
    return {std::max(0.0, 2.0 * search.nearest - double(search.radius(search.nearest))), search.point};
}

void SceneAccel::shape_hits(const Ray& ray, double t_max, int shape, CacheLineVector<SurfaceHit>& out,
                            Scratch& scratch) const {
    out.clear();
    const auto lease = scratch.take<CacheLineVector<Crossing>>();
    CacheLineVector<Crossing>& crossings = *lease;
    collect_crossings(ray, crossings);
    int last_entering = -1;  // a repeat of the same direction is one crossing reported twice
    for (const Crossing& c : crossings) {
        if (c.shape != shape || !(c.t > 0.0 && c.t < t_max)) continue;
        if (int(c.entering) == last_entering) continue;
        last_entering = int(c.entering);
        out.push_back({c.t, c.normal});
    }
}

std::optional<SceneAccel::SurfaceHit> SceneAccel::first_shape_hit(const Ray& ray, int shape, Scratch& scratch) const {
    const auto lease = scratch.take<CacheLineVector<Crossing>>();
    CacheLineVector<Crossing>& crossings = *lease;
    collect_crossings(ray, crossings, shape);
    for (const Crossing& c : crossings)
        if (c.shape == shape && c.t > 0.0) return SurfaceHit{c.t, c.normal};
    return std::nullopt;
}

void SceneAccel::trace(const Ray& ray, double t_max, RayPath& out) const {
    out.clear();
    CacheLineVector<Crossing>& crossings = out.lists.crossings;
    CacheLineVector<int>& stack = out.lists.stack;
    CacheLineVector<signed char>& last_state = out.lists.last_state;
    collect_crossings(ray, crossings);
    if (!crossings.empty() && crossings.back().region == -2) {
        ++thread_counters().truncated_rays;  // biased: reported after the render
        crossings.pop_back();
    }
    // Embree reports hits in order and the few analytic box crossings come first, so the list
    // is nearly sorted: insertion sort, stable and allocation-free (std::stable_sort allocates
    // a buffer on every call).
    for (size_t i = 1; i < crossings.size(); ++i)
        for (size_t j = i; j > 0 && crossings[j].t < crossings[j - 1].t; --j) std::swap(crossings[j], crossings[j - 1]);

    // A ray through a shared edge may report the same surface twice: drop a crossing that
    // repeats the previous direction of the same region. A region whose first surviving
    // crossing is an exit contains the origin.
    const size_t n_regions = m_scene.regions.size();
    last_state.assign(n_regions, -1);
    stack.clear();
    size_t kept = 0;
    for (const Crossing& c : crossings) {
        const bool inert = c.region < 0 && m_scene.shapes[c.shape].index_matched();
        if (inert) continue;  // a shape of ior 1 without interior: no boundary at all
        if (c.region >= 0) {
            signed char& s = last_state[c.region];
            // The first exit belongs to the innermost region: it goes to the top (back).
            if (s == -1 && !c.entering) stack.insert(stack.begin(), c.region);
            if (s == (c.entering ? 1 : 0)) continue;  // duplicate
            s = c.entering ? 1 : 0;
        }
        crossings[kept++] = c;
    }
    crossings.resize(kept);

    double t_prev = 0.0;
    const Crossing* start = nullptr;  // the crossing at t_prev
    auto emit = [&](double t_end) {
        if (stack.empty() || !(t_end > t_prev)) return;
        const int region = stack.back();
        const bool entered = start && start->entering && start->region == region && start->shape >= 0;
        MediumSegment& seg = out.segments.emplace_back(
            MediumSegment{t_prev, t_end, region, entered ? start->shape : -1, entered ? start->normal : Vec3(0.0)});
        if (entered && m_scene.shapes[start->shape].interior_textured)
            seg.entry_uv = m_scene.shapes[start->shape].uv_at(ray.at(start->t), start->triangle, start->b1, start->b2);
    };
    for (const Crossing& c : crossings) {
        if (c.t >= t_max) break;
        emit(c.t);
        t_prev = c.t;
        start = &c;
        if (c.shape >= 0 && !m_scene.shapes[c.shape].index_matched()) {
            out.surface_t = c.t;
            out.surface_shape = c.shape;
            out.surface_normal = glm::dot(c.normal, ray.dir) < 0.0 ? c.normal : -c.normal;
            out.surface_from_outside = c.entering;
            const Shape& shape = m_scene.shapes[c.shape];
            if (shape.textured()) out.surface_uv = shape.uv_at(ray.at(c.t), c.triangle, c.b1, c.b2);
            return;
        }
        if (c.entering)
            stack.push_back(c.region);
        else
            stack.erase(std::remove(stack.begin(), stack.end(), c.region), stack.end());
    }
    if (std::isfinite(t_max)) emit(t_max);
}

}  // namespace pivol
