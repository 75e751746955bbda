// Path-integral (WKB) multiple scattering; see pi_wkb.h for the estimator.
#include "integrators/pi_wkb/pi_wkb.h"

#include <algorithm>
#include <chrono>
#include <sstream>

#include "core/base/stop_request.h"
#include "core/scene/shape_measures.h"
#include "integrators/multiple_scattering/ms_regime.h"
#include "integrators/path/view_segments.h"

namespace pivol {

namespace {
// The `probes` parameter: a comma-separated subset of the probe families.
void read_probe_families(Parameters& p, bool& axes, bool& diagonals, bool& view, bool& light) {
    const std::string text = p.text("probes", "axes,diagonals,view,light",
                                    "the probes from the entry point to the medium's boundary, a comma-separated "
                                    "subset of axes, diagonals, view, light: the 6 axes and 8 body diagonals of the "
                                    "frame of d_v and w_L, d_v (the first axis), w_L");
    std::stringstream list(text);
    std::string item;
    while (std::getline(list, item, ',')) {
        if (item == "axes")
            axes = true;
        else if (item == "diagonals")
            diagonals = true;
        else if (item == "view")
            view = true;
        else if (item == "light")
            light = true;
        else
            p.fail("probes", "unknown probe family \"" + item +
                                 "\" (expected a comma-separated subset of axes, diagonals, view, light)");
    }
    if (!(axes || diagonals || view || light)) p.fail("probes", "names no probe family");
}

MsModel read_ms_model(Parameters& p, const std::string& fallback) {
    const std::string mode =
        p.choice("ms", {"wkb", "diffusion", "auto"}, fallback,
                 "multiple scattering in homogeneous media inside shapes: the path integral (wkb), the diffusion "
                 "BSSRDF (diffusion), or each channel's blend of the two by the medium's regime (auto: "
                 "docs/physics.md section 8); other media always get wkb");
    return mode == "wkb" ? MsModel::wkb : mode == "diffusion" ? MsModel::diffusion : MsModel::automatic;
}
}  // namespace

PiWkbIntegrator::PiWkbIntegrator(Parameters& p, std::string name)
    : m_name(std::move(name)),
      m_direct(p, /*environment_samples_parameter=*/false),
      m_ms(read_ms_model(p, m_name == "hybrid" ? "auto" : "wkb")),
      m_bssrdf(p),
      m_nw(p.integer("n_w", 3, 1, 16,
                     "quasi-MPPs per light; their total depths are quantiles (min to max; 1: the median) of the "
                     "straight probes")),
      m_reading_b(p.choice("path", {"A", "B"}, "A",
                           "reading A: each path has a fixed total depth and then runs straight along w_L; "
                           "reading B (for experiments; O(N^2) steps): every sample is the end point of its own "
                           "path of the depth reached, up to where that end point leaves the medium (one curve per "
                           "light: n_w, probes, weights do not apply); docs/physics.md 1.4") == "B"),
      m_dl(p.number("dl", 0.1, 1e-5, 10.0, "MPP step in scattering optical depth ...")),
      m_dl_growth(p.number("dl_growth", 0.05, 0.0, 1.0, "... or this fraction of the depth l reached, if larger")),
      m_l_cap(p.number("l_cap", 1e4, 1.0, 1e6, "largest total scattering depth of a path")),
      m_epsilon(p.number("epsilon", 1e-12, 0.0, 0.1,
                         "a path ends once its weight w = exp(-tau_a)(1 - exp(-l)) is below this in every "
                         "channel (and l > 1)")),
      m_action_weights(
          p.choice("weights", {"uniform", "action"}, "action",
                   "W_i = exp(-A_i) normalised, A = tau_a + alpha theta^2 / l_tot (measured closer to volpath: "
                   "docs/integrators.md, pi-wkb), or uniform: 1/n_w") == "action"),
      m_alpha(p.optional_number("alpha", 1e-6, 1e6, "1/(4(1-g))", "alpha of the action (only with action weights)")
                  .value_or(0.0)),
      m_phase_mode(p.choice("phase_ms", {"exact", "paper"}, "exact",
                            "P_MS: the Poisson mixture of HG(g^n) (docs/physics.md 1.5), or eq. 12 literally; for the "
                            "Gaussian phase function both are eq. 12, which is self-consistent there") == "paper"
                       ? MsPhaseMode::paper
                       : MsPhaseMode::exact),
      m_angular(p.choice("angular", {"table", "sampled"}, "table",
                         "C(cos gamma; l): closed form (exact HG) or dense direction quadrature (paper, Gaussian), or "
                         "the paper's fixed direction set (96 per technique), each tabulated once per medium") ==
                        "sampled"
                    ? MsAngularMode::sampled
                    : MsAngularMode::table) {
    read_probe_families(p, m_probe_axes, m_probe_diagonals, m_probe_view, m_probe_light);
}

void PiWkbIntegrator::prepare(const PrepareContext& context) {
    const auto& [scene, accel, log] = context;
    m_scene = &scene;
    m_accel = &accel;
    m_direct.prepare(context);
    prepare_path_integral(context);
    prepare_diffusion(context);
}

// The angular tables (and sky terms) of every medium that scatters. Built even where diffusion
// serves a region: a segment that starts inside it (the camera in the medium, a nested region's
// end) has no surface to diffuse from and takes the path integral; they are small (160 KiB).
void PiWkbIntegrator::prepare_path_integral(const PrepareContext& context) {
    const auto& [scene, accel, log] = context;
    const auto start = std::chrono::steady_clock::now();
    m_tables.clear();
    m_sky.clear();
    m_tables.resize(scene.media.size());
    m_sky.resize(scene.media.size());
    size_t bytes = 0;
    int built = 0;
    for (size_t i = 0; i < scene.media.size(); ++i) {
        if (!scene.media[i].scatters()) continue;  // no multiple scattering where nothing scatters
        m_tables[i] = std::make_unique<MsAngularTable>(scene.media[i].phase(), m_phase_mode, m_angular);
        bytes += m_tables[i]->memory_bytes();
        ++built;
        if (scene.environment)
            m_sky[i] = std::make_unique<SkyBoundaryTerm>(*scene.environment, scene.media[i].phase(), m_phase_mode);
    }
    m_march.clear();
    for (const MediumRegion& r : scene.regions) {
        MppMarchParams mp;
        mp.dl = m_dl;
        mp.dl_growth = m_dl_growth;
        mp.max_step = glm::length(r.bounds.extent()) / 64.0;
        // Two voxels: the trilinear density is smooth at that scale (one-voxel steps took longer
        // on cloud_vdb for almost the same error: BENCHMARKS.md, "pi-wkb against volpath").
        if (const double feature = scene.media[r.medium].density().feature_size(); feature > 0.0)
            mp.max_step = 2.0 * feature;
        m_march.push_back(mp);
    }
    if (built > 0)
        log.add("MS tables",
                std::string("zonal convolution C(cos, l), ") +
                    (m_phase_mode == MsPhaseMode::exact && m_angular == MsAngularMode::table ? "closed form"
                                                                                             : "directions") +
                    ", " + std::to_string(built) + " medium(s)",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), bytes);
}

// Total density depths of the n_w paths: quantiles, from min to max, of the straight-line
// depths inside the region along the probes (docs/physics.md 1.9): the axes and body
// diagonals of the frame of d_v and w_L (not the world's, so that rotating the whole scene
// rotates the probes with it and the image does not change), d_v itself and w_L.
void PiWkbIntegrator::path_depths(const Vec3& x_in, const Ray& ray, int region, const Vec3& to_light,
                                  double sigma_s_max, BundleScratch& scratch) const {
    RayPath& probe = scratch.probe;
    CacheLineVector<Vec3>& dirs = scratch.probe_dirs;
    CacheLineVector<double>&depths = scratch.probe_depths, &out = scratch.totals;
    dirs.clear();
    depths.clear();
    out.clear();
    const Vec3 e1 = ray.dir;
    const Vec3 across = to_light - glm::dot(to_light, e1) * e1;
    const Vec3 e2 = glm::length(across) > 1e-6 ? glm::normalize(across) : Frame::from_normal(e1).s;
    const Vec3 e3 = glm::cross(e1, e2);
    if (m_probe_axes) dirs.insert(dirs.end(), {e1, -e1, e2, -e2, e3, -e3});
    if (m_probe_view && !m_probe_axes) dirs.push_back(e1);  // d_v is the first axis
    if (m_probe_light) dirs.push_back(to_light);
    if (m_probe_diagonals)
        for (int c = 0; c < 8; ++c)
            dirs.push_back(glm::normalize((c & 1 ? e1 : -e1) + (c & 2 ? e2 : -e2) + (c & 4 ? e3 : -e3)));
    for (const Vec3& d : dirs) {
        m_accel->trace(Ray{x_in, d}, k_infinity, probe);
        // All of the probe's length in the region, not only up to where it first leaves: on a
        // non-convex boundary the first exit jumps where the probe grazes the surface (the
        // torus's inner side); the total length inside is continuous in the entry point.
        double depth = 0.0;
        for (const MediumSegment& s : probe.segments)
            if (s.region == region) depth += probe_density_depth(region, x_in + s.t0 * d, d, s.t1 - s.t0);
        depths.push_back(std::clamp(depth * sigma_s_max, 0.5, m_l_cap) / sigma_s_max);
    }
    std::sort(depths.begin(), depths.end());
    for (int i = 0; i < m_nw; ++i) {
        const double q = m_nw == 1 ? 0.5 : double(i) / (m_nw - 1);
        out.push_back(depths[size_t(std::lround(q * (depths.size() - 1)))]);
    }
}

// Density depth along a probe, by the midpoint rule with at most k_probe_samples points: l_tot
// is a heuristic (the paper: "naive approach worked well"), and the exact cell-by-cell depth
// of the 15 probes had cost a fifth of the render.
double PiWkbIntegrator::probe_density_depth(int region, const Vec3& x, const Vec3& d, double length) const {
    if (m_scene->media[m_scene->regions[region].medium].uniform()) return length;
    constexpr int k_probe_samples = 16;
    const int n = std::clamp(int(std::ceil(length / m_march[region].max_step)), 1, k_probe_samples);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += region_density(*m_scene, region, x + (length * (i + 0.5) / n) * d);
    return sum * length / n;
}

// W_i = 1/n_w, or exp(-A_i) normalised (docs/physics.md 1.7); the smallest action is subtracted
// first, so the weights stay finite for any A.
void PiWkbIntegrator::path_weights(BundleScratch& scratch) const {
    const CacheLineVector<double>& action = scratch.action;
    CacheLineVector<double>& W = scratch.weights;
    W.assign(action.size(), 1.0 / double(action.size()));
    if (!m_action_weights) return;
    const double a_min = *std::min_element(action.begin(), action.end());
    double sum = 0.0;
    for (size_t i = 0; i < W.size(); ++i) sum += W[i] = std::exp(-(action[i] - a_min));
    for (double& w : W) w /= sum;
}

// What every path of one camera ray's medium segment shares.
struct PiWkbIntegrator::SegmentContext {
    const Ray& ray;
    int region;
    const MsAngularTable& table;
    Coefficients unit;  // coefficients per unit density
    double sigma_s_max;
    Vec3 x_in;  // just inside the entry point, so boundary queries see it as inside
    const MppMarchParams& march;
    double alpha;  // curvature constant of the action
    double sigma_a_mean;
    SampleStream& stream;
    Scratch& scratch;
    double view_depth;  // density optical depth of the camera ray's segment, entry to exit

    // w = exp(-tau_a) (1 - e^{-l}) per channel (eq. 19 in the stable form of docs/physics.md 2),
    // with the depth in the "at least one scattering" factor no larger than the view segment's.
    // Light reaches the camera from this segment only if it scatters on the view ray: until its
    // first scattering the (reversed) photon runs straight along d_v, and one that has not
    // scattered by the segment's end leaves it unscattered (L_un). So that factor is at most
    // 1 - e^{-l_v}. The quasi-MPP turns from its start and gathers its depth l off the view ray;
    // uncapped, a view ray that only grazes a cloud's thin rim (l_v = 0.2 to 2 along the bottom
    // of cloud_vdb) took w = 1 from the bulk its path turned into (docs/physics.md 1.7).
    RGB w(double depth) const {
        const double scattered = std::min(depth, view_depth);
        RGB v;
        for (int c = 0; c < 3; ++c)
            v[c] = std::exp(-unit.sigma_a[c] * depth) * -std::expm1(-unit.sigma_s[c] * scattered);
        return v;
    }
};

// b E T_L w C over a piece of path of density depth d_depth at x, reached at density depth
// `depth` (eq. 18, docs/physics.md 1.7), with T_L the transmittance to the light over the piece;
// E and C take the light direction seen from x.
RGB PiWkbIntegrator::source(const SegmentContext& ctx, int light, const Vec3& x, double depth, double d_depth,
                            const RGB& w, const RGB& T) const {
    if (T.max() <= 0.0) return RGB(0.0);
    const LightArrival a = m_scene->lights[light]->arrival(x);
    const RGB C = ctx.table.eval(glm::dot(a.to_light, ctx.ray.dir), ctx.unit.sigma_s * depth);
    return ctx.unit.sigma_s * d_depth * a.irradiance * T * w * C;
}

RGB PiWkbIntegrator::light_transmittance(const SegmentContext& ctx, int light, const Vec3& x) const {
    return m_direct.lights().towards(light, m_scene->lights[light]->arrival(x), x, ctx.region, ctx.stream, ctx.scratch);
}

namespace {
// Mean of T over a straight step whose ends see T0 and T1, taking T exponential in between
// (exact where the light comes through a locally flat boundary): the logarithmic mean. A
// midpoint sample would alias the lit skin, one mean free path deep, that a long step crosses.
RGB exponential_mean(const RGB& T0, const RGB& T1) {
    RGB m;
    for (int c = 0; c < 3; ++c) {
        const double a = T0[c], b = T1[c];
        if (a <= 0.0 || b <= 0.0)
            m[c] = 0.5 * (a + b);
        else if (std::abs(a - b) <= 1e-9 * std::max(a, b))
            m[c] = 0.5 * (a + b);
        else
            m[c] = (a - b) / std::log(a / b);
    }
    return m;
}
}  // namespace

// Reading A: one path of total density depth `total`, then straight along w_L; its action
// A = tau_a + alpha theta^2 / l_tot (docs/physics.md 1.2, 1.9; channel mean of the absorption).
PiWkbIntegrator::PathResult PiWkbIntegrator::path_a(const SegmentContext& ctx, int light, MppDirectionField dir,
                                                    double total) const {
    PathResult r;
    Vec3 last_end(k_infinity);
    RGB T_last;  // T_L at last_end: consecutive steps share their end points
    r.exit = march_mpp(*m_scene, *m_accel, ctx.region, ctx.x_in, dir, total, ctx.sigma_s_max, ctx.march, ctx.scratch,
                       [&](const MppStep& s) {
                           if (light < 0 || s.density <= 0.0) return true;
                           const RGB w = ctx.w(s.depth);
                           if (w.max() < m_epsilon && s.depth * ctx.sigma_s_max > 1.0) return false;  // absorbed
                           const RGB T0 = s.start == last_end ? T_last : light_transmittance(ctx, light, s.start);
                           T_last = light_transmittance(ctx, light, s.end);
                           last_end = s.end;
                           r.msc += source(ctx, light, s.x, s.depth, s.density * s.ds, w, exponential_mean(T0, T_last));
                           return true;
                       });
    const double theta = angle_between(ctx.ray.dir, dir(ctx.x_in, 1.0));
    r.action = ctx.sigma_a_mean * std::min(r.exit.depth, total) + ctx.alpha * theta * theta / (ctx.sigma_s_max * total);
    return r;
}

// Reading B: the sample at depth l_k is the end of a quasi-MPP of total depth l_k, built anew
// from the entry point; the depths grow as reading A's steps do, until an end point lies
// outside the medium (that path's exit is the sky's entry) or the weight w has died out. T_L
// is averaged between consecutive end points as over reading A's steps.
PiWkbIntegrator::PathResult PiWkbIntegrator::path_b(const SegmentContext& ctx, int light, MppDirectionField dir) const {
    MppMarchParams to_the_end = ctx.march;
    to_the_end.stop_at_total = true;
    PathResult r;
    const double cap = m_l_cap / ctx.sigma_s_max;
    RGB T_last = light >= 0 ? light_transmittance(ctx, light, ctx.x_in) : RGB(0.0);
    for (double depth = 0.0; depth < cap;) {
        poll_stop_request();
        const double next =
            std::min(cap, depth + std::max(m_dl, m_dl_growth * ctx.sigma_s_max * depth) / ctx.sigma_s_max);
        r.exit = march_mpp(*m_scene, *m_accel, ctx.region, ctx.x_in, dir, next, ctx.sigma_s_max, to_the_end,
                           ctx.scratch, [](const MppStep&) { return true; });
        const double reached = std::min(r.exit.depth, next), mid = 0.5 * (depth + reached);
        const RGB w = ctx.w(mid);
        if (w.max() < m_epsilon && mid * ctx.sigma_s_max > 1.0) break;
        if (light >= 0 && reached > depth) {
            const RGB T = light_transmittance(ctx, light, r.exit.x);
            r.msc += source(ctx, light, r.exit.x, mid, reached - depth, w, exponential_mean(T_last, T));
            T_last = T;
        }
        if (!r.exit.reached_total) break;  // this end point left the medium (or ran out of steps)
        depth = next;
    }
    return r;
}

// One bundle of paths turning from d_v towards `to_light` (light < 0: straight along d_v, for
// the sky only), weighted by W_i and added to L_msc and to the sky's weight L_env.
void PiWkbIntegrator::add_bundle(const SegmentContext& ctx, int light, const Vec3& to_light, bool collect_sky,
                                 RGB& L_msc, CacheLineVector<SkyExit>& sky) const {
    const Vec3 d_v = ctx.ray.dir;
    const MppDirection fixed(d_v, to_light);
    const Light* point = light >= 0 && m_scene->lights[light]->position() ? m_scene->lights[light].get() : nullptr;
    const auto direction = [&](const Vec3& x, double t) {
        return point ? MppDirection(d_v, point->arrival(x).to_light).at(t) : fixed.at(t);
    };
    const MppDirectionField dir = direction;  // refers to it, so it must be named
    if (m_reading_b) {
        const PathResult r = path_b(ctx, light, dir);
        L_msc += r.msc;
        if (collect_sky && r.exit.left_region) sky.push_back({ctx.w(r.exit.depth), ctx.unit.sigma_s * r.exit.depth});
        return;
    }
    const auto lease = ctx.scratch.take<BundleScratch>();
    BundleScratch& scratch = *lease;
    CacheLineVector<PathResult>& paths = scratch.paths;
    paths.clear();
    scratch.action.clear();
    path_depths(ctx.x_in, ctx.ray, ctx.region, to_light, ctx.sigma_s_max, scratch);
    for (double total : scratch.totals) {
        paths.push_back(path_a(ctx, light, dir, total));
        scratch.action.push_back(paths.back().action);
    }
    path_weights(scratch);
    const CacheLineVector<double>& W = scratch.weights;
    for (size_t i = 0; i < W.size(); ++i) {
        L_msc += W[i] * paths[i].msc;
        if (collect_sky && paths[i].exit.left_region)
            sky.push_back({W[i] * ctx.w(paths[i].exit.depth), ctx.unit.sigma_s * paths[i].exit.depth});
    }
}

RGB PiWkbIntegrator::multiple_scattering(const Ray& ray, const MediumSegment& seg, SampleStream& stream,
                                         Scratch& scratch) const {
    const Medium& medium = m_scene->media[m_scene->regions[seg.region].medium];
    const MsAngularTable* table = m_tables[m_scene->regions[seg.region].medium].get();
    if (!table) return RGB(0.0);
    const Coefficients unit = medium.unit_for(entry_albedo(*m_scene, seg));
    // Nothing on the view ray to scatter: no multiple scattering reaches the camera from here
    // (SegmentContext::w), and the march through an empty stretch of a grid's box is skipped.
    const double view_depth = medium.density().integral(ray, seg.t0, seg.t1);
    if (!(view_depth > 0.0)) return RGB(0.0);
    const SegmentContext ctx{ray,
                             seg.region,
                             *table,
                             unit,
                             unit.sigma_s.max(),
                             ray.at(seg.t0 + 1e-6 * (seg.t1 - seg.t0)),
                             m_march[seg.region],
                             m_alpha > 0.0 ? m_alpha : 0.25 / (1.0 - medium.phase().mean_cosine()),
                             (unit.sigma_a.r + unit.sigma_a.g + unit.sigma_a.b) / 3.0,
                             stream,
                             scratch,
                             view_depth};
    RGB L_msc;
    const auto exits_lease = scratch.take<CacheLineVector<SkyExit>>();
    CacheLineVector<SkyExit>& exits = *exits_lease;
    exits.clear();
    const bool sky = m_scene->environment != nullptr;
    for (size_t l = 0; l < m_scene->lights.size(); ++l) {
        LightArrival a = m_scene->lights[l]->arrival(ctx.x_in);
        if (a.distance == 0.0) continue;
        // Inside a dielectric the paths turn towards the light's refracted direction at the entry
        // (docs/physics.md section 13); everywhere else this is the light's own direction.
        if (m_direct.lights().refracts())
            if (const LightArrival refracted = m_direct.lights().arrival(int(l), ctx.x_in, seg.region, stream, scratch);
                !refracted.irradiance.is_black())
                a.to_light = refracted.to_light;
        add_bundle(ctx, int(l), a.to_light, sky && l == 0, L_msc, exits);
    }
    if (sky && m_scene->lights.empty()) add_bundle(ctx, -1, ray.dir, true, L_msc, exits);
    if (!sky) return L_msc;
    return L_msc + m_sky[m_scene->regions[seg.region].medium]->radiance(ray.dir, exits, stream, scratch);
}

// Each region's share of diffusion (ms_regime.h), and the profiles of the media that have one.
void PiWkbIntegrator::prepare_diffusion(const PrepareContext& context) {
    const Scene& scene = context.scene;
    m_diffusion_share.assign(scene.regions.size(), RGB(0.0));
    if (m_ms == MsModel::wkb) return;
    std::vector<bool> wanted(scene.media.size(), false);
    for (size_t i = 0; i < scene.regions.size(); ++i) {
        const MediumRegion& r = scene.regions[i];
        const Medium& medium = scene.media[r.medium];
        if (r.shape < 0 || !medium.uniform() || !medium.scatters()) continue;
        m_diffusion_share[i] = m_ms == MsModel::diffusion ? RGB(1.0)
                                                          : diffusion_share(medium.unit(), medium.phase().mean_cosine(),
                                                                            mean_chord_length(scene.shapes[r.shape]));
        wanted[r.medium] = wanted[r.medium] || !m_diffusion_share[i].is_black();
    }
    m_bssrdf.prepare(context, m_direct.lights().shadow_method(), wanted);
}

// The region's share where diffusion can serve the segment (DiffusionBssrdf::serves), else none.
RGB PiWkbIntegrator::segment_diffusion_share(const MediumSegment& seg) const {
    const RGB& share = m_diffusion_share[seg.region];
    return !share.is_black() && m_bssrdf.serves(seg) ? share : RGB(0.0);
}

RGB PiWkbIntegrator::radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const {
    const auto along = [&](const Ray& r, const RayPath& p, SampleStream& s, Scratch& sc) { return leg(r, p, s, sc); };
    // Behind a dielectric the diffusion exitance leaves through the interface (diffusion_bssrdf.h).
    const auto through_interface = [&](const Ray& r, const RayPath& p, SampleStream& s, Scratch& sc) {
        if (m_ms == MsModel::wkb) return RGB(0.0);  // no diffusion model was prepared
        const int region = m_bssrdf.served_region_behind(p);
        if (region < 0 || m_diffusion_share[region].is_black()) return RGB(0.0);
        return m_diffusion_share[region] * m_bssrdf.radiance_behind(r, p, region, s, sc);
    };
    return trace_through_dielectrics(*m_scene, *m_accel, ray, stream, scratch, along, through_interface);
}

ViewLeg PiWkbIntegrator::leg(const Ray& ray, const RayPath& path, SampleStream& stream, Scratch& scratch) const {
    const auto shares_lease = scratch.take<CacheLineVector<RGB>>();
    CacheLineVector<RGB>& shares = *shares_lease;
    shares.clear();
    for (const MediumSegment& seg : path.segments) shares.push_back(segment_diffusion_share(seg));
    ViewLeg v = m_direct.leg(ray, path, stream, scratch, shares);
    for_each_view_segment(*m_scene, ray, path, [&](size_t i, const MediumSegment& seg, const RGB& T_view) {
        const RGB& share = shares[i];
        if (share.min() < 1.0)
            v.radiance += T_view * (RGB(1.0) - share) * multiple_scattering(ray, seg, stream, scratch);
        if (!share.is_black()) v.radiance += T_view * share * m_bssrdf.entry_radiance(ray, seg, stream, scratch);
    });
    return v;
}

}  // namespace pivol
