// Ray queries against the scene's boundaries: one Embree scene holds every mesh, box and
// sphere (spheres as exact user geometry); grid media that no shape bounds add their own
// box analytically. trace() turns the crossings along a ray into the intervals spent inside
// each medium (innermost medium wins where regions nest) up to the first surface that is not
// index-matched (opaque or dielectric).
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "core/base/cache_line_vector.h"
#include "core/base/scratch.h"
#include "core/scene/scene.h"

namespace pivol {

struct MediumSegment {
    double t0, t1;
    int region;  // index into Scene::regions
    // Set when the segment starts where the ray enters its region's own shape: that shape and
    // its outward normal there (the diffusion integrator's exit point); else -1.
    int entry_shape = -1;
    Vec3 entry_normal{0.0};
    Vec2 entry_uv{0.0};  // the texture coordinates there, where the region's medium is textured
};

// The albedo a path takes in `seg` (medium.h): the texture's at the segment's start where its
// medium is textured and the ray enters it there; none otherwise.
inline std::optional<RGB> entry_albedo(const Scene& scene, const MediumSegment& seg) {
    const MediumRegion& region = scene.regions[seg.region];
    if (seg.entry_shape < 0 || seg.entry_shape != region.shape) return std::nullopt;
    return scene.media[region.medium].albedo_entering_at(seg.entry_uv);
}

// One crossing of a shape's boundary (or a standalone grid's box) along a ray, as SceneAccel
// collects them.
struct BoundaryCrossing {
    double t;
    int region;  // -1: none (an opaque surface, or a dielectric without interior)
    int shape;
    bool entering;
    Vec3 normal;
    unsigned triangle = 0;  // of a mesh, with the hit's barycentric coordinates
    float b1 = 0.0f, b2 = 0.0f;
};

// What a ray meets up to its first surface that is not index-matched: an opaque one, where it
// ends, or a dielectric, where it reflects or refracts (the media beyond are then the next
// ray's business).
struct RayPath {
    CacheLineVector<MediumSegment> segments;  // ordered, disjoint
    double surface_t = k_infinity;            // first opaque or dielectric surface, if any
    int surface_shape = -1;
    Vec3 surface_normal{0.0};           // unit, facing the ray's origin side
    Vec2 surface_uv{0.0};               // texture coordinates there, of a textured surface only
    bool surface_from_outside = false;  // the ray meets the surface from the shape's outside

    // The surface hit, moved off the surface towards the ray's side so that rays leaving it
    // do not hit it again.
    Vec3 surface_point(const Ray& ray) const { return off_surface(ray, 1.0); }
    // The same moved to the far side, where a refracted ray starts (in the media beyond).
    Vec3 surface_point_beyond(const Ray& ray) const { return off_surface(ray, -1.0); }

    void clear() {
        segments.clear();
        surface_t = k_infinity;
        surface_shape = -1;
    }

    // SceneAccel::trace's working lists, kept with the path they fill (a RayPath is its user's
    // scratch already), so a warm path traces without allocating.
    struct TraceLists {
        CacheLineVector<BoundaryCrossing> crossings;
        CacheLineVector<int> stack;
        CacheLineVector<signed char> last_state;  // per region: -1 unknown, 0 outside, 1 inside
    };
    TraceLists lists;

private:
    Vec3 off_surface(const Ray& ray, double side) const {
        const double offset = 1e-6 * (max_abs_component(ray.origin) + surface_t + 1e-3);
        return ray.at(surface_t) + surface_normal * (side * offset);
    }
};

// Boundary crossings collected along one ray at most (a pathological mesh could give any
// number); a ray past it is cut short there and counted (RenderCounters::truncated_rays).
constexpr int k_max_crossings_per_ray = 4096;

class SceneAccel {
public:
    explicit SceneAccel(const Scene& scene);
    ~SceneAccel();
    SceneAccel(const SceneAccel&) = delete;
    SceneAccel& operator=(const SceneAccel&) = delete;

    // Media intervals along the ray for t in (0, t_max), cut at the first opaque or dielectric
    // surface (a shadow ray that meets a dielectric is blocked: scene_transmittance).
    // The media containing the origin are found from the crossings themselves (a region whose
    // first crossing along the ray is an exit contains the origin), so cameras and shadow-ray
    // origins inside media need no special case.
    void trace(const Ray& ray, double t_max, RayPath& out) const;

    struct SurfaceHit {
        double t;
        Vec3 normal;  // unit, outward
    };
    // Where the ray crosses shape `shape`'s boundary for t in (0, t_max), in order (a shared
    // edge reported twice counts once): the surface probes of the diffusion integrator.
    void shape_hits(const Ray& ray, double t_max, int shape, CacheLineVector<SurfaceHit>& out, Scratch& scratch) const;
    // The first of them (the same as shape_hits(...).front(), found with fewer Embree queries):
    // manifold NEE's walk on a mesh, which re-traces towards the interface at every Newton step.
    std::optional<SurfaceHit> first_shape_hit(const Ray& ray, int shape, Scratch& scratch) const;

    // The distance from p to the nearest boundary of any shape, or to the box of a medium that
    // bounds itself (a grid without a shape; 0 inside such a box): no ray from p crosses a
    // boundary before it, so a path may move that far from p without tracing (volpath's walks
    // in dense media). At most `cap`.
    double clearance(const Vec3& p, double cap) const { return nearest_surface(p, cap).clearance; }
    struct NearestSurface {
        double clearance;
        std::optional<Vec3> point;  // the nearest point of a shape's boundary, where one set the clearance
    };
    // The clearance and where on a shape it was found (the direction towards the surface that
    // volpath's zero-variance walks steer by).
    NearestSurface nearest_surface(const Vec3& p, double cap) const;

    // The region that shape `shape` bounds (its interior), or -1.
    int region_of_shape(int shape) const { return m_region_of_shape[shape]; }

    bool has_bvh() const { return m_embree != nullptr; }
    double build_seconds() const { return m_build_seconds; }
    size_t triangle_count() const { return m_triangles; }

private:
    using Crossing = BoundaryCrossing;
    // Every crossing along the ray, or up to the first one of shape `stop_at` beyond the origin.
    void collect_crossings(const Ray& ray, CacheLineVector<Crossing>& out, int stop_at = -1) const;

    const Scene& m_scene;
    std::vector<int> m_region_of_shape;
    std::vector<int> m_standalone_regions;
    struct EmbreeState;
    std::unique_ptr<EmbreeState> m_embree;
    double m_build_seconds = 0.0;
    size_t m_triangles = 0;
};

}  // namespace pivol
