// The unbiased volumetric random walk (Novak et al. 2018 STAR, Sec. 4-5; Miller et al. 2019):
// `volpath`, the reference every approximation is measured against, is this walk alone;
// `mc-diffusion` is the same walk that a WalkEnd (walk_end.h) may end early.
//
// - Chromatic media by spectral MIS over R, G, B (hero-channel sampling, Wilkie et al. 2014,
//   with the path-space balance heuristic of Miller et al. 2019): one channel per path drives
//   every distance decision; each channel's value is divided by the mean of the three
//   channels' path densities, so no channel's weight can explode (skim milk's sigma_t differs
//   by 2.7x between red and blue).
// - Free flights: homogeneous media by exact exponential sampling with the hero's sigma_t;
//   grids by delta tracking against the 16^3 majorant grid (empty cells skipped), one majorant
//   for all channels, real or null events chosen with the hero's probabilities. Absorption is
//   folded into the weights (no absorption event), so paths end by Russian roulette only.
// - Next-event estimation to every delta light at every scattering vertex, shadow rays by
//   ratio tracking; the environment by its own importance sampling (environment.h) and phase
//   sampling combined with the balance heuristic (environment_lighting.h), at diffuse surfaces
//   with the cosine lobe in the phase function's place.
// - Clear balls (on by default): at a vertex in a homogeneous medium the distance to the nearest
//   surface (SceneAccel::clearance, an Embree point query, reused while the walk stays well
//   inside the ball) bounds every ray from it. A free flight that lands inside that distance
//   traces nothing (the hero's exponential distance is drawn first; past the ball the flight goes
//   on from its edge, exponential flights being memoryless); a shadow ray whose transmittance is
//   bounded by e^{-sigma_t d} below 1 % is traced by Russian roulette with probability
//   bound / 1 %. The estimator is unchanged in expectation; deep in skim milk most vertices need
//   neither a trace nor a shadow ray.
// - Zero-variance walks (on by default; zero_variance_guide.h, docs/physics.md 3.2): in a
//   homogeneous medium that a shape bounds, half the scattering vertices take the next direction
//   and free path from Dwivedi sampling towards the clear ball's nearest surface point, weighted
//   by both techniques' densities per channel (one-sample MIS), so walks return to the surface
//   sooner; the weights against light segments and environment sampling stay the phase
//   function's (any partition of unity keeps their sum exact).
// - Textured media (medium.h): a walk takes the albedo at the surface point where it enters
//   (through an index-matched boundary or by refraction) for every collision until it enters
//   again; the zero-variance guide stays that of the medium's mean albedo, a sampling choice
//   whose weights hold for any albedo.
// - Russian roulette on the throughput only; index-matched boundaries change the medium and
//   nothing else (they are not vertices and never counted).
// - Dielectric boundaries (core/scene/dielectric.h) reflect or refract by the unpolarised
//   Fresnel probability: specular vertices, counted like others, with no light-sampling half.
//   A shadow ray from inside one towards a delta light is replaced by the refracted path that
//   manifold next-event estimation finds (manifold_nee.h; parameter manifold_nee); with it
//   off, or for shadow rays that meet a dielectric from outside (two interfaces), the light is
//   blocked, and such insides are lit by the environment alone, reached by phase sampling
//   through the interface.
//   Dielectrics do not nest (the loader refuses it), so the outside of each has index 1.
//
// Parameters (volpath's, docs/integrators.md): declared in the constructor.
#pragma once
#include <optional>
#include <vector>

#include "integrators/interface/integrator.h"
#include "integrators/path/manifold_nee.h"
#include "integrators/walk/walk_end.h"
#include "integrators/walk/zero_variance_guide.h"

namespace pivol {

class VolumeWalk {
public:
    explicit VolumeWalk(Parameters& params);
    void prepare(const PrepareContext& context);
    // Radiance along the camera ray by one walk; with an `end`, the walk stops where the end
    // says and takes the rest of its light from it.
    // lobe_pdf > 0: the ray leaves a vertex, which has sampled the environment, along a direction
    // drawn from a lobe of that density (an escape is weighed against the environment's samples).
    RGB radiance(const Ray& ray, SampleStream& stream, Scratch& scratch, const WalkEnd* end,
                 double lobe_pdf = 0.0) const;
    // Next-event estimates at x of light scattered towards w_out by `scatterer`'s phase function,
    // through this walk's scene, every shadow ray traced: the delta lights', each times
    // weight(light) (none traced where it is 0), and the environment's sampled half.
    RGB delta_lights_through(const Vec3& x, const Vec3& w_out, const Medium& scatterer, SampleStream& stream,
                             Scratch& scratch, FunctionRef<double(size_t light)> weight) const;
    RGB environment_through(const Vec3& x, const Vec3& w_out, const Medium& scatterer, SampleStream& stream,
                            Scratch& scratch) const;

private:
    struct Collision;
    // Per-channel path value over the hero channel's path density (beta) and per-channel path
    // density over the hero's (ratio).
    struct PathWeights {
        RGB beta, ratio;
        int hero;
        // The albedo taken where the path last entered a textured medium (medium.h); none yet.
        std::optional<RGB> albedo;
        // Records a sampled event whose per-channel density is pdf and value f.
        void record(const RGB& f, const RGB& pdf) {
            beta *= f / pdf[hero];
            ratio *= pdf / pdf[hero];
        }
    };
    // A ball that holds no boundary (SceneAccel::clearance): a path inside it is in one region.
    struct ClearBall {
        Vec3 centre{0.0};
        double radius = -1.0;               // none yet
        std::optional<Vec3> surface_point;  // the nearest surface point found from the centre
    };
    // The direction a zero-variance-guided vertex chose, by either technique, with what the
    // one-sample MIS of its free path needs.
    struct GuidedStep {
        double direction_ratio;  // the guide's direction density over the phase function's
        RGB stretched;           // the guide's extinction along the direction, per channel
        bool guided;             // which technique sampled it
    };
    const Medium& region_medium(int region) const { return m_scene->media[m_scene->regions[region].medium]; }
    // Samples the next real (scattering) collision along the ray past t_from (where the flight
    // already is: collisions before it were ruled out), updating the weights for every event on
    // the way; false when the ray leaves all media without one.
    bool sample_collision(const Ray& ray, const RayPath& path, double t_from, PathWeights& w, SampleStream& stream,
                          Collision& out) const;
    // The hero's exponential free flight in homogeneous `medium` from a vertex `clear` away from
    // any surface: true, with its distance t, when it collides within that distance (no ray
    // traced); otherwise the weights have passed the first `clear` of it, and the flight goes on
    // from there by sample_collision (exponential flights are memoryless).
    bool flight_in_ball(const Medium& medium, double clear, PathWeights& w, SampleStream& stream, double& t) const;
    // How far (at least) the vertex x in `medium` is from any surface: from `ball` while it has
    // a mean free path left or while no query could find one, else from a new nearest-surface
    // query (which becomes the ball); 0 where balls are off or the medium is not homogeneous.
    // The ball around x that a nearest-surface query finds.
    ClearBall ball_at(const Vec3& x) const;
    // With `for_guide`, the ball is kept (the surface point found) even where balls are off.
    double clearance(const Vec3& x, const Medium& medium, int hero, ClearBall& ball, bool for_guide) const;
    // The unit direction from x towards the nearest surface that `ball` knows, where region's
    // zero-variance guide steers a walk; nullopt where none does.
    std::optional<Vec3> towards_surface(const Vec3& x, int region, const ClearBall& ball) const;
    // The next direction from a scattering vertex in `region` reached along w_in, guided
    // towards `to_surface` or from the phase function (one-sample MIS); fills `step`.
    Vec3 sample_guided_direction(const Vec3& w_in, int region, const Vec3& to_surface, SampleStream& stream,
                                 GuidedStep& step) const;
    // The free flight from a guided vertex along `ray` (in region c.region, `clear` from any
    // surface): the distance from the technique that chose the direction, the weights by both
    // techniques' densities; then on past the region by sample_collision.
    bool guided_flight(const Ray& ray, const GuidedStep& step, double clear, PathWeights& w, SampleStream& stream,
                       RayPath& path, Collision& c) const;
    // Whether x is at least `depth` from every surface: from `ball` where it tells, else from a
    // new nearest-surface query (which becomes the ball). For a walk end's handover.
    bool deeper_than(const Vec3& x, double depth, ClearBall& ball) const;
    // Where the vertex just reached was sampled from, when that vertex also sent light segments
    // (below): its phase function, the pdf of the direction taken and each delta light's
    // direction there (zero where the light sent none).
    struct SegmentOrigin {
        const PhaseFunction* phase = nullptr;  // null: no segments, no weights
        double direction_pdf = 0.0;
        CacheLineVector<Vec3>* to_light = nullptr;
        // The balance heuristic's weight of delta light `light`'s next-event estimate at the
        // vertex reached along `arrived` against this origin's segments (1 where it sent none).
        double partner_weight(size_t light, const Vec3& arrived) const;
    };
    // Where the vertex just reached was sampled from, when that vertex lies inside a rough
    // dielectric and sent rough-interface segments (below): the direction it was reached along,
    // its phase function, and each delta light's refracted direction there (zero: none).
    struct InterfaceOrigin {
        const PhaseFunction* phase = nullptr;  // null: no segments, no weights
        Vec3 arrived{0.0};
        int shape = -1;  // the rough dielectric around the vertex
        HenyeyGreensteinPhase lobe{0.0};
        CacheLineVector<Vec3>* centres = nullptr;
        // The balance heuristic's weight of the rough-interface next-event estimate of light
        // `light` at the surface point reached straight from the vertex along `dir`, against the
        // segment that would have found it (1 where the vertex sent none).
        double partner_weight(size_t light, const Vec3& dir) const;
    };
    // Rough-interface segments from medium vertex x inside the rough dielectric of `region`,
    // reached along `arrived` (`clear` its clearance): for each delta light, a direction sampled
    // around the light's refracted path to x (manifold NEE through the smooth macro surface), a
    // straight ray to the interface, and the light transmitted there (rough_interface.h), weighted
    // by the balance heuristic against the path's own phase-sampled direction into the same
    // surface point, whose next-event estimate there takes the partner weight. The sun through a
    // slightly rough surface is a narrow lobe that the walk's own directions find by chance:
    // sparkles, which this samples directly. Fills origin.
    // `path` is the caller's, for the segments' traces.
    RGB rough_interface_segments(const Vec3& x, const Vec3& arrived, int region, double clear, SampleStream& stream,
                                 Scratch& scratch, RayPath& path, InterfaceOrigin& origin) const;
    // Light arriving at medium vertex x by delta lights and environment sampling; `clear` > 0 is
    // the vertex's clearance in its homogeneous medium (shadow rays then cross at least that).
    // Each delta light's share is multiplied by weight(light): its balance heuristic against the
    // light segments that the vertex before sent (SegmentOrigin::partner_weight).
    RGB next_event(const Vec3& x, const Vec3& w_out, const Medium& medium, double clear, SampleStream& stream,
                   Scratch& scratch, FunctionRef<double(size_t light)> weight) const;
    // The environment's share of next_event.
    RGB environment_half(const Vec3& x, const Vec3& w_out, const Medium& medium, double clear, SampleStream& stream,
                         Scratch& scratch) const;
    // One delta light's share of next_event (without the weight).
    RGB delta_light(const Vec3& x, const Vec3& w_out, const Medium& medium, double clear, const Light& light,
                    SampleStream& stream, Scratch& scratch) const;
    // Light segments from medium vertex x of `region` (`clear` its clearance), reached along
    // `arrived`: with probability k_segment_share, for each delta light a direction sampled from
    // the phase function around the light's direction, a free flight along it and that light's
    // share at the collision, weighted by the balance heuristic against the same vertex reached by
    // the path's own phase-sampled direction (docs/physics.md 3.1). It takes the forward peak's
    // spike out of next-event estimation where a path heads for the light. Fills origin.to_light.
    // `path` is the caller's, for the segments' traces.
    RGB light_segments(const Vec3& x, const Vec3& arrived, int region, double clear, const PathWeights& w,
                       SampleStream& stream, Scratch& scratch, RayPath& path, SegmentOrigin& origin) const;

    int m_max_depth;
    int m_rr_depth;
    bool m_clear_balls;
    bool m_manifold_nee_on;
    bool m_light_segments;
    bool m_zero_variance;
    bool m_rough_segments;
    std::vector<int> m_rough_shape_of_region;                // the rough dielectric a region is the inside of, or -1
    std::optional<ManifoldNee> m_refracted_guide;            // the segments' lobe centres (as through smooth surfaces)
    std::vector<std::optional<ZeroVarianceGuide>> m_guides;  // per region: homogeneous insides of shapes
    std::optional<ManifoldNee> m_manifold_nee;               // when on and the scene has a dielectric
    // Whether a walk end's unscattered delta light is what next-event estimation sees: not with
    // manifold_nee off and a dielectric (the end's light refracts in, shadow rays' is blocked).
    bool m_end_sees_shadow_rays_light = true;
    const Scene* m_scene = nullptr;
    const SceneAccel* m_accel = nullptr;
};

}  // namespace pivol
