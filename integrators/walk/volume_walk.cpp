// Unbiased volumetric random walks; see volume_walk.h for the estimator.
#include "integrators/walk/volume_walk.h"

#include <algorithm>

#include "core/base/sampling.h"
#include "core/base/stats.h"
#include "core/base/stop_request.h"
#include "core/media/tracking.h"
#include "integrators/light_cache/light_transmittance.h"
#include "integrators/path/environment_lighting.h"
#include "integrators/path/rough_interface.h"
#include "integrators/path/specular_chain.h"

namespace pivol {

namespace {
constexpr int k_vertex_cap = 1000000;
// Where a bound on a shadow ray's transmittance falls below this, next-event estimation is
// played by Russian roulette with survival probability bound / k_shadow_threshold: a surviving
// contribution is at most this fraction of the light's unattenuated one, so the noise added is
// small, while most shadow rays from deep inside a dense medium are never traced.
constexpr double k_shadow_threshold = 0.01;
// The probability that a medium vertex sends its light segments (volume_walk.h); the MIS weights
// count them as that fraction of a sample, so the estimate is the same at any share. The shares
// 1, 0.5 and 0.25 are equally efficient within their noise, and a half costs less time than every
// vertex (measured in BENCHMARKS.md, "Light segments (issue 13, targets 1 and 2)").
constexpr double k_segment_share = 0.5;
// The probability that a guided vertex (zero_variance_guide.h) samples its direction and free
// path by the guide rather than classically: the defensive half of the one-sample mixture keeps
// every weight within twice the classical one where the guide is poor.
constexpr double k_guided_share = 0.5;

// The probability of tracing a shadow ray of length `distance` from a vertex `clear` from any
// surface of its homogeneous medium: it first crosses min(clear, distance) of it, so its largest
// transmittance bounds it (1 without a ball).
double shadow_survival(const RGB& sigma_t, double clear, double distance) {
    if (!(clear > 0.0)) return 1.0;
    return std::min(1.0, std::exp(-sigma_t.min() * std::min(clear, distance)) / k_shadow_threshold);
}
}  // namespace

double VolumeWalk::SegmentOrigin::partner_weight(size_t light, const Vec3& arrived) const {
    if (!phase || (*to_light)[light] == Vec3(0.0)) return 1.0;
    const double q = phase->eval((*to_light)[light], arrived);
    return direction_pdf / (direction_pdf + k_segment_share * q);
}

struct VolumeWalk::Collision {
    double t;
    int region;
};

VolumeWalk::VolumeWalk(Parameters& p)
    : m_max_depth(
          p.integer("max_depth", -1, -1, k_vertex_cap,
                    "scattering (or surface) vertices allowed; -1 is unlimited; 1 gives single scattering plus the "
                    "unscattered light")),
      m_rr_depth(p.integer("rr_depth", 3, 0, k_vertex_cap,
                           "vertices before Russian roulette (on the throughput) may end a path")),
      m_clear_balls(p.choice("clear_balls", {"on", "off"}, "on",
                             "on: inside homogeneous media, free flights that stay within the distance to the "
                             "nearest surface trace no ray, and shadow rays that must cross much of the medium are "
                             "played by Russian roulette (the same estimate, less work); off: every flight and "
                             "shadow ray is traced") == "on"),
      m_manifold_nee_on(p.choice("manifold_nee", {"on", "off"}, "on",
                                 "delta lights seen from inside a dielectric: on, through the refracted path that "
                                 "manifold next-event estimation finds (one per light and vertex); off, blocked "
                                 "by the interface, so the inside is lit by the environment alone") == "on"),
      m_light_segments(p.choice("light_segments", {"on", "off"}, "on",
                                "on: half the medium vertices (at random) also send, per delta light, a flight "
                                "along a direction sampled around the light's and take that light's share at its "
                                "collision, combined with the path's own next vertex by MIS: less variance from the "
                                "phase function's forward peak (1.3-1.5x the efficiency on the shipped scenes); "
                                "off: next-event estimation alone") == "on"),
      m_zero_variance(p.choice("zero_variance", {"on", "off"}, "on",
                               "on: inside homogeneous media bounded by a shape, half the scattering vertices (at "
                               "random) sample the next direction and free path towards the nearest surface "
                               "(Dwivedi sampling, steered by the medium's highest albedo), combined with the "
                               "classical half by MIS; media of albedo near 1 are left alone; off: classical "
                               "sampling everywhere") == "on"),
      m_rough_segments(p.choice("rough_segments", {"on", "off"}, "on",
                                "on: medium vertices inside a rough dielectric also send, per delta light, a "
                                "direction around the light's refracted path to the surface and take the light "
                                "transmitted there, combined with the path's own directions by MIS: no sparkles "
                                "from a slightly rough surface in the sun; off: the light is found only where the "
                                "path's own direction meets the surface") == "on") {}

void VolumeWalk::prepare(const PrepareContext& context) {
    m_scene = &context.scene;
    m_accel = &context.accel;
    m_manifold_nee.reset();
    if (m_manifold_nee_on && m_scene->first_dielectric_shape() >= 0)
        m_manifold_nee.emplace(*m_scene, *m_accel, TransmittanceMethod::ratio_tracking, RoughInterfaces::block);
    // A walk end's light refracts in through every interface (manifold NEE's as_smooth rule);
    // shadow rays' is blocked by a rough one, or by every one with manifold_nee off.
    const bool rough = std::any_of(m_scene->shapes.begin(), m_scene->shapes.end(),
                                   [](const Shape& s) { return s.rough_dielectric(); });
    m_end_sees_shadow_rays_light = (m_manifold_nee_on && !rough) || m_scene->first_dielectric_shape() < 0;
    m_rough_shape_of_region.assign(m_scene->regions.size(), -1);
    m_refracted_guide.reset();
    if (m_rough_segments && rough && !m_scene->lights.empty()) {
        m_refracted_guide.emplace(*m_scene, *m_accel, TransmittanceMethod::ratio_tracking, RoughInterfaces::as_smooth);
        for (size_t r = 0; r < m_scene->regions.size(); ++r) {
            const int shape = m_scene->regions[r].shape;
            if (shape >= 0 && m_scene->shapes[shape].rough_dielectric()) m_rough_shape_of_region[r] = shape;
        }
    }
    m_guides.assign(m_scene->regions.size(), std::nullopt);
    if (!m_zero_variance) return;
    for (size_t r = 0; r < m_scene->regions.size(); ++r) {
        const Medium& medium = region_medium(int(r));
        if (m_scene->regions[r].shape < 0 || !medium.uniform()) continue;
        ZeroVarianceGuide guide(medium.unit(), medium.phase());
        if (!guide.inert()) m_guides[r].emplace(guide);
    }
}

bool VolumeWalk::sample_collision(const Ray& ray, const RayPath& path, double t_from, PathWeights& w,
                                  SampleStream& stream, Collision& out) const {
    const int h = w.hero;
    for (const MediumSegment& seg : path.segments) {
        if (seg.t1 <= t_from) continue;
        const Medium& medium = m_scene->media[m_scene->regions[seg.region].medium];
        if (seg.t0 >= t_from)
            if (const std::optional<RGB> albedo = entry_albedo(*m_scene, seg)) w.albedo = albedo;
        const Coefficients unit = medium.unit_for(w.albedo);
        const RGB unit_sigma_t = unit.sigma_t();
        bool collided = false;
        auto collide = [&](double t, const RGB& f, const RGB& pdf) {
            w.record(f, pdf);
            out = {t, seg.region};
            collided = true;
            return false;
        };
        medium.density().for_each_majorant(
            ray, std::max(seg.t0, t_from), seg.t1, [&](const MajorantSegment& maj, DensityAlongRay density) {
                if (maj.tight) {
                    // The majorant is the extinction itself: the hero's exponential free flight,
                    // no null collisions, absorption folded into f.
                    const RGB sigma_t = unit_sigma_t * maj.max_density;
                    const bool passed =
                        sample_tentative_collisions(maj.t0, maj.t1, sigma_t[h], stream, [&](double t, double step) {
                            const RGB T = exp_neg(sigma_t * step);
                            return collide(t, unit.sigma_s * maj.max_density * T, sigma_t * T);
                        });
                    if (!passed) return false;
                    const RGB T = exp_neg(sigma_t * (maj.t1 - maj.t0));
                    w.record(T, T);
                    return !w.beta.is_black();
                }
                // Delta tracking against one grey majorant for all channels (its transmittance is
                // the same in every channel and cancels in f / pdf); at each tentative collision a
                // real (scattering) or null event, chosen with the hero's probabilities.
                const double sigma_maj = maj.max_density * unit_sigma_t.max();
                return sample_tentative_collisions(maj.t0, maj.t1, sigma_maj, stream, [&](double t, double) {
                    const double rho = density(t);
                    const RGB sigma_t = unit_sigma_t * rho;
                    if (stream.next() * sigma_maj < sigma_t[h]) return collide(t, unit.sigma_s * rho, sigma_t);
                    const RGB sigma_n = RGB(sigma_maj) - sigma_t;
                    w.record(sigma_n, sigma_n);
                    return true;
                });
            });
        if (collided || w.beta.is_black()) return collided;
    }
    return false;
}

bool VolumeWalk::flight_in_ball(const Medium& medium, double clear, PathWeights& w, SampleStream& stream,
                                double& t) const {
    const Coefficients unit = medium.unit_for(w.albedo);
    const RGB sigma_t = unit.sigma_t();
    t = sample_unit_exponential(stream.next()) / sigma_t[w.hero];
    if (t < clear) {
        const RGB T = exp_neg(sigma_t * t);
        w.record(unit.sigma_s * T, sigma_t * T);
        return true;
    }
    const RGB T = exp_neg(sigma_t * clear);
    w.record(T, T);
    return false;
}

RGB VolumeWalk::delta_light(const Vec3& x, const Vec3& w_out, const Medium& medium, double clear, const Light& light,
                            SampleStream& stream, Scratch& scratch) const {
    const LightArrival a = light.arrival(x);
    if (a.irradiance.is_black()) return RGB(0.0);
    const double p = shadow_survival(medium.unit().sigma_t(), clear, a.distance);
    if (p < 1.0 && stream.next() >= p) return RGB(0.0);
    // Through a dielectric around x as well (manifold_nee.h): the refracted path is no shorter
    // than the straight one, so the same survival bound holds.
    if (m_manifold_nee) {
        const LightArrival refracted = m_manifold_nee->arrival(x, light, stream, scratch);
        return refracted.irradiance * medium.phase().eval(-refracted.to_light, w_out) / p;
    }
    const RGB T = scene_transmittance(*m_scene, *m_accel, Ray{x, a.to_light}, a.distance,
                                      TransmittanceMethod::ratio_tracking, stream, scratch);
    return a.irradiance * medium.phase().eval(-a.to_light, w_out) * T / p;
}

RGB VolumeWalk::delta_lights_through(const Vec3& x, const Vec3& w_out, const Medium& scatterer, SampleStream& stream,
                                     Scratch& scratch, FunctionRef<double(size_t light)> weight) const {
    RGB L;
    for (size_t j = 0; j < m_scene->lights.size(); ++j)
        if (const double w = weight(j); w > 0.0)
            L += w * delta_light(x, w_out, scatterer, 0.0, *m_scene->lights[j], stream, scratch);
    return L;
}

RGB VolumeWalk::environment_through(const Vec3& x, const Vec3& w_out, const Medium& scatterer, SampleStream& stream,
                                    Scratch& scratch) const {
    return environment_half(x, w_out, scatterer, 0.0, stream, scratch);
}

RGB VolumeWalk::environment_half(const Vec3& x, const Vec3& w_out, const Medium& medium, double clear,
                                 SampleStream& stream, Scratch& scratch) const {
    const double p = shadow_survival(medium.unit().sigma_t(), clear, k_infinity);
    if (!m_scene->environment || (p < 1.0 && stream.next() >= p)) return RGB(0.0);
    // The environment-sampling half; the phase-sampled half is the path's next ray.
    return environment_sampled_half(*m_scene, *m_accel, x, PhaseLobe(medium.phase(), -w_out),
                                    TransmittanceMethod::ratio_tracking, stream, scratch) /
           p;
}

RGB VolumeWalk::next_event(const Vec3& x, const Vec3& w_out, const Medium& medium, double clear, SampleStream& stream,
                           Scratch& scratch, FunctionRef<double(size_t light)> weight) const {
    RGB L;
    for (size_t j = 0; j < m_scene->lights.size(); ++j)
        L += weight(j) * delta_light(x, w_out, medium, clear, *m_scene->lights[j], stream, scratch);
    return L + environment_half(x, w_out, medium, clear, stream, scratch);
}

RGB VolumeWalk::light_segments(const Vec3& x, const Vec3& arrived, int region, double clear, const PathWeights& w,
                               SampleStream& stream, Scratch& scratch, RayPath& path, SegmentOrigin& origin) const {
    const Medium& medium = region_medium(region);
    const PhaseFunction& phase = medium.phase();
    RGB L;
    origin.to_light->assign(m_scene->lights.size(), Vec3(0.0));
    for (size_t j = 0; j < m_scene->lights.size(); ++j) {
        const LightArrival a = m_scene->lights[j]->arrival(x);
        if (!a.irradiance.is_black()) (*origin.to_light)[j] = a.to_light;
    }
    if (stream.next() >= k_segment_share) return L;  // the partner's weights count the share either way
    for (size_t j = 0; j < m_scene->lights.size(); ++j) {
        const Light& light = *m_scene->lights[j];
        if ((*origin.to_light)[j] == Vec3(0.0)) continue;
        const PhaseSample q = phase.sample((*origin.to_light)[j], stream);  // q(dir) = p(to_light, dir)
        const double p = phase.eval(arrived, q.dir);                        // the path's own pdf of that direction
        PathWeights segment = w;
        segment.beta *= p / q.value;
        // The flight as the path's own: inside the vertex's clear ball without a trace.
        const Ray ray{x, q.dir};
        Collision c{0.0, region};
        double left = 0.0;  // the clearance the collision keeps
        if (clear > 0.0 && flight_in_ball(medium, clear, segment, stream, c.t)) {
            left = clear - c.t;
        } else {
            if (segment.beta.is_black()) continue;
            m_accel->trace(ray, k_infinity, path);
            if (!sample_collision(ray, path, clear, segment, stream, c)) continue;
        }
        if (segment.beta.is_black()) continue;
        L += segment.beta / segment.ratio.mean() * (q.value / (p + k_segment_share * q.value)) *
             delta_light(ray.at(c.t), -q.dir, region_medium(c.region), left, light, stream, scratch);
    }
    return L;
}

double VolumeWalk::InterfaceOrigin::partner_weight(size_t light, const Vec3& dir) const {
    if (!phase || (*centres)[light] == Vec3(0.0)) return 1.0;
    const double p = phase->eval(arrived, dir);
    return p / (p + lobe.eval((*centres)[light], dir));
}

RGB VolumeWalk::rough_interface_segments(const Vec3& x, const Vec3& arrived, int region, double clear,
                                         SampleStream& stream, Scratch& scratch, RayPath& path,
                                         InterfaceOrigin& origin) const {
    const Medium& medium = region_medium(region);
    // Deep inside, where a segment would cross so much of the medium that less than 1 % of the
    // light could remain (the clear ball's bound), none is sent and the walk's own estimate counts
    // in full: a partition of the paths decided by the path itself, so the sum stays exact.
    origin.phase = nullptr;
    if (shadow_survival(medium.unit().sigma_t(), clear, k_infinity) < 1.0) return RGB(0.0);
    const int shape = m_rough_shape_of_region[region];
    // A lobe about as wide as the interface's transmission lobe (alpha), never a spike.
    const double alpha = ggx_alpha(m_scene->shapes[shape].dielectric()->roughness);
    origin.phase = &medium.phase();
    origin.arrived = arrived;
    origin.shape = shape;
    origin.lobe = HenyeyGreensteinPhase{std::clamp(1.0 - alpha, 0.0, 0.95)};
    origin.centres->assign(m_scene->lights.size(), Vec3(0.0));
    RGB L;
    for (size_t j = 0; j < m_scene->lights.size(); ++j) {
        const LightArrival a = m_refracted_guide->arrival(x, *m_scene->lights[j], stream, scratch);
        if (a.irradiance.is_black()) continue;
        (*origin.centres)[j] = a.to_light;
        const PhaseSample q = origin.lobe.sample(a.to_light, stream.next2());
        const double p = medium.phase().eval(arrived, q.dir);
        const Ray ray{x, q.dir};
        m_accel->trace(ray, k_infinity, path);
        if (path.surface_shape != shape || path.surface_from_outside) continue;
        const RGB T = path_transmittance(*m_scene, ray, path, TransmittanceMethod::ratio_tracking, stream);
        if (T.is_black()) continue;
        L += T * (p / (p + q.value)) *
             rough_interface_delta_lighting(*m_scene, *m_accel, ray, path, TransmittanceMethod::ratio_tracking, stream,
                                            scratch, [&](size_t i) { return i == j ? 1.0 : 0.0; });
    }
    return L;
}

VolumeWalk::ClearBall VolumeWalk::ball_at(const Vec3& x) const {
    const SceneAccel::NearestSurface nearest = m_accel->nearest_surface(x, k_infinity);
    return {x, nearest.clearance, nearest.point};
}

double VolumeWalk::clearance(const Vec3& x, const Medium& medium, int hero, ClearBall& ball, bool for_guide) const {
    if (!(m_clear_balls || for_guide) || !medium.uniform()) return 0.0;
    const double mean_free_path = 1.0 / medium.unit().sigma_t()[hero];
    const double moved = glm::length(x - ball.centre), left = ball.radius - moved;
    const double clear = [&] {
        // A ball with less than a mean free path left would mostly send the next flight to a trace.
        if (left >= mean_free_path) return left;
        // The distance to the nearest surface grows by at most the distance moved: near the
        // surface a new query could not find a mean free path either.
        if (ball.radius >= 0.0 && ball.radius + moved < mean_free_path) return std::max(left, 0.0);
        ball = ball_at(x);
        return ball.radius;
    }();
    return m_clear_balls ? clear : 0.0;
}

std::optional<Vec3> VolumeWalk::towards_surface(const Vec3& x, int region, const ClearBall& ball) const {
    if (!m_guides[region] || !ball.surface_point) return std::nullopt;
    const Vec3 d = *ball.surface_point - x;
    const double len = glm::length(d);
    if (!(len > 0.0)) return std::nullopt;
    return d / len;
}

Vec3 VolumeWalk::sample_guided_direction(const Vec3& w_in, int region, const Vec3& to_surface, SampleStream& stream,
                                         GuidedStep& step) const {
    const ZeroVarianceGuide& guide = *m_guides[region];
    step.guided = stream.next() < k_guided_share;
    const Vec3 w = step.guided ? guide.sample_direction(w_in, to_surface, stream)
                               : region_medium(region).phase().sample(w_in, stream).dir;
    step.direction_ratio = guide.direction_ratio(w_in, w, to_surface);
    step.stretched = guide.stretched_sigma_t(w, to_surface);
    return w;
}

bool VolumeWalk::guided_flight(const Ray& ray, const GuidedStep& step, double clear, PathWeights& w,
                               SampleStream& stream, RayPath& path, Collision& c) const {
    const Coefficients unit = region_medium(c.region).unit_for(w.albedo);
    const RGB sigma_t = unit.sigma_t();
    const double t = sample_unit_exponential(stream.next()) / (step.guided ? step.stretched : sigma_t)[w.hero];
    // The phase function is a common factor of both techniques' densities and of the path's
    // value: it cancels, leaving the free paths' densities, the guided one over the direction
    // ratio's share.
    auto collide = [&] {
        const RGB T = exp_neg(sigma_t * t), G = exp_neg(step.stretched * t);
        w.record(unit.sigma_s * T,
                 (1.0 - k_guided_share) * sigma_t * T + k_guided_share * step.direction_ratio * step.stretched * G);
        c.t = t;
        return true;
    };
    if (t < clear) return collide();
    m_accel->trace(ray, k_infinity, path);
    const double exit =
        !path.segments.empty() && path.segments.front().region == c.region ? path.segments.front().t1 : 0.0;
    if (t < exit) return collide();
    const RGB T = exp_neg(sigma_t * exit), G = exp_neg(step.stretched * exit);
    w.record(T, (1.0 - k_guided_share) * T + k_guided_share * step.direction_ratio * G);
    if (w.beta.is_black()) return false;
    return sample_collision(ray, path, exit, w, stream, c);
}

bool VolumeWalk::deeper_than(const Vec3& x, double depth, ClearBall& ball) const {
    if (depth <= 0.0) return true;
    const double moved = glm::length(x - ball.centre);
    if (ball.radius >= 0.0 && ball.radius - moved >= depth) return true;
    if (ball.radius >= 0.0 && ball.radius + moved < depth) return false;
    ball = ball_at(x);
    return ball.radius >= depth;
}

RGB VolumeWalk::radiance(const Ray& camera_ray, SampleStream& stream, Scratch& scratch, const WalkEnd* end,
                         double lobe_pdf) const {
    // The walk's own path, and a second one for the traces of its vertices' segments.
    const auto path_lease = scratch.take<RayPath>(), side_lease = scratch.take<RayPath>();
    RayPath &path = *path_lease, &side = *side_lease;
    RGB L;
    // Spectral MIS (Wilkie et al. 2014; Miller et al. 2019): distances are sampled with one
    // "hero" channel per path; the path's value per channel is beta / mean(ratio), the one-
    // sample balance heuristic over the three channels' path densities.
    PathWeights w{RGB(1.0), RGB(1.0), std::min(2, int(stream.next() * 3.0)), std::nullopt};
    auto throughput = [&w] { return w.beta / w.ratio.mean(); };
    Ray ray = camera_ray;  // lobe_pdf > 0: the ray was sampled from a lobe, so escaping is MIS-weighted
    ClearBall ball;        // the last one found, free of surfaces (none yet)
    Collision c{};
    double clear = 0.0;  // > 0: the ray starts at a vertex of region c.region that far from any surface
    const auto to_light = scratch.take<CacheLineVector<Vec3>>();
    SegmentOrigin origin{nullptr, 0.0, &*to_light};  // the last vertex's light segments, if it sent any
    std::optional<GuidedStep> guided;                // the ray's direction was chosen by the guide's MIS
    const auto centres = scratch.take<CacheLineVector<Vec3>>();
    InterfaceOrigin rough_origin{nullptr, Vec3(0.0), -1, HenyeyGreensteinPhase{0.0}, &*centres};
    for (int vertices = 0;;) {
        poll_stop_request();
        bool scattered = false;
        double t;
        if (guided) {
            scattered = !w.beta.is_black() && guided_flight(ray, *guided, clear, w, stream, path, c);
            guided.reset();
        } else if (clear > 0.0 && flight_in_ball(region_medium(c.region), clear, w, stream, t)) {
            c.t = t;
            scattered = true;
        } else if (!w.beta.is_black()) {
            m_accel->trace(ray, k_infinity, path);
            scattered = sample_collision(ray, path, clear, w, stream, c);
        }
        clear = 0.0;
        if (w.beta.is_black()) break;
        if (!scattered && path.surface_shape < 0) {  // left the scene
            if (m_scene->environment) {
                const double mis = lobe_pdf > 0.0 ? lobe_sampled_weight(*m_scene, ray.dir, lobe_pdf) : 1.0;
                L += throughput() * m_scene->environment->radiance(ray.dir) * mis;
            }
            break;
        }
        if (m_max_depth >= 0 && vertices >= m_max_depth) break;
        if (scattered && end &&
            end->ends_walk(c.region, vertices, [&](double depth) { return deeper_than(ray.at(c.t), depth, ball); })) {
            L += throughput() * end->in_scattered(ray.at(c.t), -ray.dir, c.region, stream, scratch, [&](int light) {
                return origin.partner_weight(size_t(light), ray.dir);
            });
            break;
        }
        if (++vertices >= k_vertex_cap) {
            ++thread_counters().path_cap_hits;
            break;
        }
        if (scattered) {
            const Vec3 x = ray.at(c.t), w_out = -ray.dir;
            const Medium& medium = region_medium(c.region);
            clear = clearance(x, medium, w.hero, ball, m_guides[c.region].has_value());
            L += throughput() * next_event(x, w_out, medium, clear, stream, scratch,
                                           [&](size_t j) { return origin.partner_weight(j, ray.dir); });
            // Continue along a direction sampled from the phase function around the ray (the
            // adjoint direction; phase/pdf = 1), or by the guide's mixture, whose weights the
            // flight records. MIS weights against light segments and environment sampling stay
            // those of the phase function's density: any partition of unity keeps the sum exact.
            PhaseSample ps;
            if (const std::optional<Vec3> to_surface = towards_surface(x, c.region, ball)) {
                guided.emplace();
                ps.dir = sample_guided_direction(ray.dir, c.region, *to_surface, stream, *guided);
                ps.value = medium.phase().eval(ray.dir, ps.dir);
            } else {
                ps = medium.phase().sample(ray.dir, stream);
            }
            origin.phase = nullptr;
            rough_origin.phase = nullptr;
            if (m_refracted_guide && m_rough_shape_of_region[c.region] >= 0 &&
                (m_max_depth < 0 || vertices < m_max_depth) && vertices + 1 < k_vertex_cap)
                L += throughput() *
                     rough_interface_segments(x, ray.dir, c.region, clear, stream, scratch, side, rough_origin);
            // Segments only where the vertex that the path reaches next takes its next-event
            // estimate, or a walk end its equal (their MIS partner): not past max_depth or the
            // cap, nor where an end may stop the walk with delta light that shadow rays do not see
            // (manifold_nee off behind a dielectric: a diffusion tail's light refracts in).
            if (m_light_segments && (!end || m_end_sees_shadow_rays_light || vertices < end->fewest_orders()) &&
                (m_max_depth < 0 || vertices < m_max_depth) && vertices + 1 < k_vertex_cap) {
                L += light_segments(x, ray.dir, c.region, clear, w, stream, scratch, side, origin);
                origin = {&medium.phase(), ps.value, &*to_light};
            }
            ray = Ray{x, ps.dir};
            lobe_pdf = ps.value;
        } else if (const Shape& shape = m_scene->shapes[path.surface_shape]; shape.dielectric()) {
            origin.phase = nullptr;
            // A rough interface is a vertex with light sampling (rough_interface.h); a smooth one
            // has none: whatever the next ray reaches (the environment, after any chain of them)
            // counts in full there (its pdf 0).
            if (shape.dielectric()->rough()) {
                // Reached straight from a vertex that sent rough-interface segments to this surface.
                const bool partnered =
                    rough_origin.phase && rough_origin.shape == path.surface_shape && !path.surface_from_outside;
                L += throughput() *
                     rough_interface_delta_lighting(
                         *m_scene, *m_accel, ray, path, TransmittanceMethod::ratio_tracking, stream, scratch,
                         [&](size_t j) { return partnered ? rough_origin.partner_weight(j, ray.dir) : 1.0; });
                L += throughput() * rough_interface_environment_half(*m_scene, *m_accel, ray, path,
                                                                     TransmittanceMethod::ratio_tracking, stream,
                                                                     scratch);
            }
            rough_origin.phase = nullptr;
            const InterfaceCrossing next = cross_interface(*m_scene, ray, path, w.beta, stream);
            if (shape.interior_textured && path.surface_from_outside &&
                glm::dot(next.ray.dir, path.surface_normal) < 0.0)
                w.albedo = m_scene->media[shape.interior_medium].albedo_entering_at(path.surface_uv);  // refracted in
            ray = next.ray;
            lobe_pdf = next.pdf;
        } else {  // an opaque surface: its lobe takes the phase function's place
            origin.phase = nullptr;
            rough_origin.phase = nullptr;
            const Vec3 p = path.surface_point(ray);
            const OpaqueSurface& surface = *m_scene->shapes[path.surface_shape].opaque();
            const SurfaceView at{path.surface_normal, -ray.dir, path.surface_uv};
            const SurfaceLobe lobe(surface, at);
            w.beta *= surface.reflectance(at);
            L += throughput() * surface_delta_lighting(*m_scene, *m_accel, p, lobe, TransmittanceMethod::ratio_tracking,
                                                       stream, scratch);
            if (m_scene->environment)
                L += throughput() * environment_sampled_half(*m_scene, *m_accel, p, lobe,
                                                             TransmittanceMethod::ratio_tracking, stream, scratch);
            const LobeSample next = lobe.sample(stream);  // f cos over pdf: the reflectance, already in beta
            ray = Ray{p, next.dir};
            lobe_pdf = next.pdf;
        }
        if (vertices >= m_rr_depth) {
            const double q = std::max(0.0, 1.0 - throughput().max());
            if (stream.next() < q) break;
            w.beta *= 1.0 / (1.0 - q);
        }
    }
    return L;
}

}  // namespace pivol
