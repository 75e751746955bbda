// Diffusion BSSRDF integrated over the object's surface by probe rays; see diffusion_bssrdf.h.
#include "integrators/diffusion/diffusion_bssrdf.h"

#include <algorithm>
#include <chrono>

#include "accel/scene_transmittance.h"
#include "core/base/sampling.h"
#include "integrators/path/environment_lighting.h"
#include "integrators/path/specular_chain.h"

namespace pivol {

namespace {
constexpr double k_axis_probability[3] = {0.5, 0.25, 0.25};  // the normal, then the two tangents

// The normalised lobe of light crossing a dielectric boundary inwards, (1 - F(cos)) cos / (c pi)
// about the outward normal (c = 1 - 2 C1(exterior)), sampled exactly by rejection from the
// cosine lobe (accepted with probability 1 - F; on average c, over 0.9 for eta <= 1.5).
class TransmittedCosineLobe : public DirectionLobe {
public:
    TransmittedCosineLobe(const Vec3& n, const DiffusionBoundary& boundary)
        : m_cosine(n), m_n(n), m_boundary(boundary) {}
    LobeSample sample(SampleStream& stream) const override {
        for (;;) {
            const LobeSample s = m_cosine.sample(stream);
            if (stream.next() < m_boundary.transmittance(glm::dot(m_n, s.dir))) return {s.dir, pdf(s.dir)};
        }
    }
    double pdf(const Vec3& dir) const override {
        const double cosine = glm::dot(m_n, dir);
        return cosine > 0.0 ? cosine * m_boundary.exit_weight(cosine) * k_inv_pi : 0.0;
    }

private:
    CosineLobe m_cosine;
    Vec3 m_n;
    const DiffusionBoundary& m_boundary;
};
}  // namespace

DiffusionBssrdf::DiffusionBssrdf(Parameters& p)
    : m_grid_model(p.choice("diffusion_model", {"beam", "grid"}, "grid",
                            "beam: the photon beam diffusion BSSRDF of a half-space; grid: a diffusion solve over "
                            "the object's volume") == "grid"),
      m_probe_samples(p.integer("probe_samples", 1, 1, 1024,
                                "beam model: surface probes per camera sample where the view ray enters a diffusing "
                                "medium")) {
    m_grid_settings.resolution =
        p.integer("grid_resolution", m_grid_settings.resolution, 0, 512,
                  "grid model: cells along the longest side of each diffusing object's bounding box; 0: cells of "
                  "0.3 transport mean free paths, at most 4 million");
}

void DiffusionBssrdf::prepare(const PrepareContext& context, TransmittanceMethod shadow_method,
                              const std::vector<bool>& wanted) {
    const auto& [scene, accel, log] = context;
    m_scene = &scene;
    m_accel = &accel;
    m_shadow_method = shadow_method;
    m_boundaries.clear();
    for (size_t i = 0; i < scene.regions.size(); ++i) m_boundaries.push_back(region_boundary(scene, int(i)));
    m_profiles.clear();
    m_grids.clear();
    m_grids.resize(scene.regions.size());
    if (m_grid_model) prepare_grids(context, wanted);
    prepare_profiles(context, wanted);
}

// One set of profiles per medium and boundary index that a region with a shape needs and no
// grid serves (with the grid model: textured media).
void DiffusionBssrdf::prepare_profiles(const PrepareContext& context, const std::vector<bool>& wanted) {
    const auto& [scene, accel, log] = context;
    const auto start = std::chrono::steady_clock::now();
    size_t bytes = 0;
    int levels = 0;
    std::vector<std::pair<int, double>> built;  // (medium, eta) of each profile
    m_profile_of_region.assign(scene.regions.size(), -1);
    for (size_t i = 0; i < scene.regions.size(); ++i) {
        const MediumRegion& r = scene.regions[i];
        const Medium& m = scene.media[r.medium];
        // Homogeneous, scattering media only: the profile assumes constant coefficients.
        if (r.shape < 0 || !m.uniform() || !m.scatters() || (!wanted.empty() && !wanted[r.medium]) || m_grids[i])
            continue;
        const std::pair<int, double> key{r.medium, m_boundaries[i].eta};
        const auto same = std::find(built.begin(), built.end(), key);
        m_profile_of_region[i] = int(same - built.begin());
        if (same != built.end()) continue;
        built.push_back(key);
        m_profiles.push_back(std::make_unique<AlbedoProfiles>(m, m_boundaries[i]));
        bytes += m_profiles.back()->memory_bytes();
        levels += m_profiles.back()->levels();
    }
    if (!built.empty())
        log.add("diffusion",
                "photon beam diffusion profiles, " + std::to_string(built.size()) + " medium(s), " +
                    std::to_string(levels) + " albedo level(s)",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), bytes);
}

// One solve per region that a wanted, uniform, scattering medium fills inside its own shape.
void DiffusionBssrdf::prepare_grids(const PrepareContext& context, const std::vector<bool>& wanted) {
    const Scene& scene = context.scene;
    for (size_t i = 0; i < scene.regions.size(); ++i)
        if (grid_diffusion_serves(scene, int(i)) && (wanted.empty() || wanted[scene.regions[i].medium]))
            m_grids[i] = GridDiffusion::build(context, int(i), m_grid_settings);
}

bool DiffusionBssrdf::serves(const MediumSegment& seg) const {
    return seg.entry_shape >= 0 && seg.entry_shape == m_scene->regions[seg.region].shape && serves_region(seg.region);
}

int DiffusionBssrdf::served_region_behind(const RayPath& path) const {
    const int region = m_accel->region_of_shape(path.surface_shape);
    return region >= 0 && serves_region(region) ? region : -1;
}

bool DiffusionBssrdf::serves_region(int region) const {
    if (m_scene->regions[region].shape < 0) return false;
    return m_grids[region] != nullptr || m_profile_of_region[region] >= 0;
}

RGB DiffusionBssrdf::entry_radiance(const Ray& ray, const MediumSegment& seg, SampleStream& stream,
                                    Scratch& scratch) const {
    if (!serves(seg) || entered_by_refraction(*m_scene, seg)) return RGB(0.0);
    return radiance(ray.at(seg.t0), seg.entry_normal, -ray.dir, seg.region, entry_albedo(*m_scene, seg), stream,
                    scratch);
}

RGB DiffusionBssrdf::radiance_behind(const Ray& ray, const RayPath& path, int region, SampleStream& stream,
                                     Scratch& scratch) const {
    const Medium& medium = m_scene->media[m_scene->regions[region].medium];
    return radiance(ray.at(path.surface_t), path.surface_normal, -ray.dir, region,
                    medium.albedo_entering_at(path.surface_uv), stream, scratch);
}

RGB DiffusionBssrdf::radiance(const Vec3& x_o, const Vec3& n_o, const Vec3& w_o, int region,
                              const std::optional<RGB>& albedo, SampleStream& stream, Scratch& scratch) const {
    const double mu = std::abs(glm::dot(n_o, w_o));
    return m_grids[region]
               ? m_grids[region]->radiance(x_o, mu)
               : beam_radiance(x_o, n_o, region, albedo, stream, scratch) * m_boundaries[region].exit_weight(mu);
}

// (1/pi) integral of R(|x_o - x_i|) E(x_i) dA over the object's surface, by probe rays: M/pi.
RGB DiffusionBssrdf::beam_radiance(const Vec3& x_o, const Vec3& n_o, int region, const std::optional<RGB>& albedo,
                                   SampleStream& stream, Scratch& scratch) const {
    const auto hits_lease = scratch.take<CacheLineVector<SceneAccel::SurfaceHit>>();
    CacheLineVector<SceneAccel::SurfaceHit>& hits = *hits_lease;
    const int shape = m_scene->regions[region].shape;
    const BlendedProfile profile = m_profiles[m_profile_of_region[region]]->at(albedo);
    const DiffusionBoundary& boundary = m_boundaries[region];
    const Frame frame = Frame::from_normal(n_o);
    const Vec3 axes[3] = {frame.n, frame.s, frame.t};
    RGB sum;
    for (int i = 0; i < m_probe_samples; ++i) {
        const double u_axis = stream.next();
        const int a = u_axis < 0.5 ? 0 : (u_axis < 0.75 ? 1 : 2);
        const int channel = std::min(2, int(stream.next() * 3.0));
        const double r = profile.sample_radius(channel, stream.next()), r_max = profile.max_radius(channel);
        const double phi = 2.0 * k_pi * stream.next();
        if (!(r < r_max)) continue;
        const Vec3 &w = axes[a], &u = axes[(a + 1) % 3], &v = axes[(a + 2) % 3];
        const double half_length = std::sqrt(r_max * r_max - r * r);
        const Ray probe{x_o + r * (std::cos(phi) * u + std::sin(phi) * v) + half_length * w, -w};
        m_accel->shape_hits(probe, 2.0 * half_length, shape, hits, scratch);
        if (hits.empty()) continue;
        const size_t k = std::min(hits.size() - 1, size_t(stream.next() * hits.size()));
        const Vec3 x_i = probe.at(hits[k].t), n_i = hits[k].normal;
        // The density of x_i over the surface: every axis and channel could have chosen it.
        const Vec3 d = x_i - x_o;
        double pdf = 0.0;
        for (int b = 0; b < 3; ++b) {
            const double r_b = glm::length(d - glm::dot(d, axes[b]) * axes[b]);
            if (!(r_b > 0.0)) continue;
            double p_r = 0.0;
            for (int c = 0; c < 3; ++c) p_r += profile.pdf_radius(c, r_b) / 3.0;
            pdf += k_axis_probability[b] * p_r / (2.0 * k_pi * r_b) * std::abs(glm::dot(n_i, axes[b]));
        }
        pdf /= double(hits.size());
        if (!(pdf > 0.0)) continue;
        // Just outside x_i. Embree's hit distance is a float, so x_i lies up to ~1e-7 t off the
        // surface: behind a dielectric the offset must exceed that, or the shadow rays start
        // inside and the interface blocks many of them (measured: BENCHMARKS.md, "Translucent
        // objects: `skin_torus` (issue 11, first measurement)", its last paragraph); an
        // index-matched boundary keeps its offset (the side changes nothing but ~1e-7 of depth).
        const double scale = max_abs_component(x_i) + 1e-3 + (boundary.index_matched() ? 0.0 : hits[k].t);
        const Vec3 p = x_i + n_i * (1e-6 * scale);
        sum += profile.exitance(glm::length(d)) * irradiance(p, n_i, boundary, stream, scratch) / pdf;
    }
    return sum / (k_pi * m_probe_samples);
}

// Irradiance at p, just outside a surface point of outward normal n, from the delta lights and
// the environment, through whatever lies between, times the boundary's transmittance 1 - F of
// each direction: what enters.
RGB DiffusionBssrdf::irradiance(const Vec3& p, const Vec3& n, const DiffusionBoundary& boundary, SampleStream& stream,
                                Scratch& scratch) const {
    RGB E;
    for (const auto& light : m_scene->lights) {
        const LightArrival a = light->arrival(p);
        const double cosine = glm::dot(n, a.to_light);
        if (!(cosine > 0.0) || a.irradiance.is_black()) continue;
        E += a.irradiance * (cosine * boundary.transmittance(cosine)) *
             scene_transmittance(*m_scene, *m_accel, Ray{p, a.to_light}, a.distance, m_shadow_method, stream, scratch);
    }
    if (!m_scene->environment) return E;
    // E = int L T cos dw = pi times the average of L T over the cosine lobe cos / pi; behind a
    // dielectric int L T (1 - F) cos dw = c pi times the average over (1 - F) cos / (c pi).
    if (boundary.index_matched())
        return E +
               k_pi * environment_through_lobe(*m_scene, *m_accel, p, CosineLobe(n), m_shadow_method, stream, scratch);
    return E + boundary.diffuse_transmittance() * k_pi *
                   environment_through_lobe(*m_scene, *m_accel, p, TransmittedCosineLobe(n, boundary), m_shadow_method,
                                            stream, scratch);
}

}  // namespace pivol
