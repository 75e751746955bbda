// Path-integral (WKB) multiple scattering; see pi_wkb.h for the estimator.
#include "integrators/pi_wkb.h"

#include <algorithm>
#include <chrono>
#include <sstream>

namespace pivol {

PiWkbIntegrator::PiWkbIntegrator(JsonReader& p)
    : m_direct(p, /*environment_single_scattering=*/false),
      m_nw(p.integer("n_w", 3, 1, 16)),
      m_dl(p.number("dl", 0.1, 1e-5, 10.0)),
      m_dl_growth(p.number("dl_growth", 0.05, 0.0, 1.0)),
      m_l_cap(p.number("l_cap", 1e4, 1.0, 1e6)),
      m_action_weights(p.choice("weights", {"uniform", "action"}, std::string("action")) == "action"),
      m_alpha(p.has("alpha") ? p.number("alpha", {}, 1e-6, 1e6) : 0.0),
      m_phase_mode(p.choice("phase_ms", {"exact", "paper"}, std::string("exact")) == "paper" ? MsPhaseMode::paper
                                                                                           : MsPhaseMode::exact),
      m_angular(p.choice("angular", {"table", "sampled"}, std::string("table")) == "sampled" ? MsAngularMode::sampled
                                                                                           : MsAngularMode::table) {}

std::string PiWkbIntegrator::parameter_summary() const {
    std::ostringstream os;
    os << m_direct.parameter_summary() << " n_w=" << m_nw << " dl=" << m_dl << " dl_growth=" << m_dl_growth
       << " l_cap=" << m_l_cap << " weights=" << (m_action_weights ? "action" : "uniform");
    if (m_alpha > 0.0) os << " alpha=" << m_alpha;
    os << " phase_ms=" << (m_phase_mode == MsPhaseMode::paper ? "paper" : "exact")
       << " angular=" << (m_angular == MsAngularMode::sampled ? "sampled" : "table") << " path=A";
    return os.str();
}

void PiWkbIntegrator::prepare(const Scene& scene, const SceneAccel& accel, BuildLog& log) {
    m_scene = &scene;
    m_accel = &accel;
    m_direct.prepare(scene, accel, log);
    const auto start = std::chrono::steady_clock::now();
    m_tables.clear();
    size_t bytes = 0;
    for (size_t i = 0; i < scene.media.size(); ++i) {
        if (!scene.media[i].scatters()) {  // no multiple scattering where nothing scatters
            m_tables.push_back(nullptr);
            continue;
        }
        try {
            m_tables.push_back(std::make_unique<MsAngularTable>(scene.media[i].phase(), m_phase_mode, m_angular));
            bytes += 257 * 161 * sizeof(float);
        } catch (const std::invalid_argument&) {
            throw InputError(scene.file, "/media/" + std::to_string(i) + "/phase",
                             "pi-wkb supports isotropic and henyey_greenstein phase functions so far");
        }
    }
    m_march.clear();
    for (const MediumRegion& r : scene.regions) {
        MppMarchParams mp;
        mp.dl = m_dl;
        mp.dl_growth = m_dl_growth;
        mp.max_step = glm::length(r.bounds.extent()) / 64.0;
        if (const GridMedium* g = scene.media[r.medium].grid()) {
            const Mat4& m = g->density->index_to_world();
            mp.max_step = std::min({glm::length(Vec3(m[0])), glm::length(Vec3(m[1])), glm::length(Vec3(m[2]))});
        }
        m_march.push_back(mp);
    }
    if (!m_tables.empty())
        log.add("MS tables",
                std::string("zonal convolution C(cos, l), ") +
                    (m_phase_mode == MsPhaseMode::exact && m_angular == MsAngularMode::table ? "closed form" : "directions") +
                    ", " + std::to_string(m_tables.size()) + " medium(s)",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), bytes);
}

// Total density depths of the n_w paths: quantiles, from min to max, of the straight-line
// depths to the region's boundary along the axes, the diagonals, d_v and w_L (PHYSICS.md 1.9).
// The axes are those of the frame of d_v and w_L, not the world's, so that rotating the
// whole scene rotates the probes with it (the image does not change).
std::vector<double> PiWkbIntegrator::path_depths(const Vec3& x_in, const Ray& ray, int region, const Vec3& to_light,
                                                 double sigma_s_max) const {
    thread_local RayPath probe;
    const Vec3 e1 = ray.dir;
    const Vec3 across = to_light - glm::dot(to_light, e1) * e1;
    const Vec3 e2 = glm::length(across) > 1e-6 ? glm::normalize(across) : Frame::from_normal(e1).s;
    const Vec3 e3 = glm::cross(e1, e2);
    std::vector<Vec3> dirs = {e1, -e1, e2, -e2, e3, -e3, to_light};
    for (int c = 0; c < 8; ++c) dirs.push_back(glm::normalize((c & 1 ? e1 : -e1) + (c & 2 ? e2 : -e2) + (c & 4 ? e3 : -e3)));
    const Medium& medium = m_scene->media[m_scene->regions[region].medium];
    std::vector<double> depths;
    for (const Vec3& d : dirs) {
        m_accel->trace(Ray{x_in, d}, k_infinity, probe);
        double depth = 0.0;
        for (const MediumSegment& s : probe.segments) {
            if (s.region != region || s.t0 > 1e-12) continue;
            if (medium.is_homogeneous()) depth = s.t1;
            else depth = optical_depth(medium, Ray{x_in, d}, 0.0, s.t1).max() / medium.grid()->sigma_per_density.sigma_t().max();
        }
        depths.push_back(std::clamp(depth * sigma_s_max, 0.5, m_l_cap) / sigma_s_max);
    }
    std::sort(depths.begin(), depths.end());
    std::vector<double> out;
    for (int i = 0; i < m_nw; ++i) {
        const double q = m_nw == 1 ? 0.5 : double(i) / (m_nw - 1);
        out.push_back(depths[size_t(std::lround(q * (depths.size() - 1)))]);
    }
    return out;
}

// W_i = 1/n_w, or exp(-A_i) normalised (PHYSICS.md 1.7); the smallest action is subtracted
// first, so the weights stay finite for any A.
std::vector<double> PiWkbIntegrator::path_weights(const std::vector<double>& action) const {
    std::vector<double> W(action.size(), 1.0 / double(action.size()));
    if (!m_action_weights) return W;
    const double a_min = *std::min_element(action.begin(), action.end());
    double sum = 0.0;
    for (size_t i = 0; i < W.size(); ++i) sum += W[i] = std::exp(-(action[i] - a_min));
    for (double& w : W) w /= sum;
    return W;
}

RGB PiWkbIntegrator::multiple_scattering(const Ray& ray, const MediumSegment& seg, SampleStream& stream) const {
    const MediumRegion& region = m_scene->regions[seg.region];
    const Medium& medium = m_scene->media[region.medium];
    const MsAngularTable* table = m_tables[region.medium].get();
    if (!table) return RGB(0.0);
    const Coefficients unit = medium.homogeneous() ? medium.homogeneous()->sigma : medium.grid()->sigma_per_density;
    const double sigma_s_max = unit.sigma_s.max();
    // Start just inside the entry point, so the boundary query sees the point as inside.
    const Vec3 x_in = ray.at(seg.t0 + 1e-6 * (seg.t1 - seg.t0));
    const MppMarchParams& march = m_march[seg.region];
    RGB L_msc, L_env;
    auto w_of = [&](double depth) {  // w = exp(-tau_a) (1 - e^{-l}) per channel (eq. 19, stable)
        RGB w;
        for (int c = 0; c < 3; ++c) w[c] = std::exp(-unit.sigma_a[c] * depth) * -std::expm1(-unit.sigma_s[c] * depth);
        return w;
    };
    // The paper's path weight exp(-A), A = tau_a + alpha theta^2 / l_tot (PHYSICS.md 1.2, 1.9),
    // with alpha = 1/(4(1-g)) unless given; channel means of the absorption.
    const double alpha = m_alpha > 0.0 ? m_alpha : 0.25 / (1.0 - medium.phase().mean_cosine());
    const double sigma_a_mean = (unit.sigma_a.r + unit.sigma_a.g + unit.sigma_a.b) / 3.0;
    // One bundle of n_w paths turning towards `to_light`; light < 0: straight paths for the sky.
    auto bundle = [&](int light, const Vec3& to_light, bool collect_sky) {
        const MppDirection dir(ray.dir, to_light);
        const std::vector<double> totals = path_depths(x_in, ray, seg.region, to_light, sigma_s_max);
        // Per thread and reused: this runs for every camera ray that meets a medium.
        thread_local std::vector<RGB> path_msc, path_env;
        thread_local std::vector<double> action;
        path_msc.clear();
        path_env.clear();
        action.clear();
        for (double total : totals) {
            RGB L_path;
            const MppExit exit = march_mpp(*m_scene, *m_accel, seg.region, x_in, dir, total, sigma_s_max, march,
                                           [&](const MppStep& s) {
                if (light < 0 || s.density <= 0.0) return true;
                const RGB w = w_of(s.depth);
                if (w.max() < 1e-12 && s.depth * sigma_s_max > 1.0) return false;  // absorbed: nothing more
                const LightArrival a = m_scene->lights[light].arrival(s.x);
                const RGB T = m_direct.lights().towards(light, a, s.x, seg.region, stream);
                RGB C;
                for (int c = 0; c < 3; ++c) C[c] = table->eval(glm::dot(a.to_light, ray.dir), unit.sigma_s[c] * s.depth);
                L_path += unit.sigma_s * (s.density * s.ds) * a.irradiance * T * w * C;
                return true;
            });
            path_msc.push_back(L_path);
            path_env.push_back(collect_sky && exit.left_region ? w_of(exit.depth) : RGB(0.0));
            const double theta = dir.angle();
            action.push_back(sigma_a_mean * std::min(exit.depth, total) + alpha * theta * theta / (sigma_s_max * total));
        }
        const std::vector<double> W = path_weights(action);
        for (size_t i = 0; i < W.size(); ++i) {
            L_msc += W[i] * path_msc[i];
            L_env += W[i] * path_env[i];
        }
    };
    const bool sky = m_scene->environment.has_value();
    for (size_t l = 0; l < m_scene->lights.size(); ++l) {
        const LightArrival a = m_scene->lights[l].arrival(x_in);
        if (a.distance == 0.0) continue;
        bundle(int(l), a.to_light, sky && l == 0);
    }
    if (sky && m_scene->lights.empty()) bundle(-1, ray.dir, true);
    return L_msc + L_env * m_scene->environment_radiance();
}

RGB PiWkbIntegrator::radiance(const Ray& ray, SampleStream& stream) const {
    thread_local RayPath path;
    m_accel->trace(ray, k_infinity, path);
    RGB L = m_direct.radiance_along(ray, path, stream);
    RGB T_view(1.0);
    for (const MediumSegment& seg : path.segments) {
        const Medium& medium = m_scene->media[m_scene->regions[seg.region].medium];
        L += T_view * multiple_scattering(ray, seg, stream);
        T_view *= exp_neg(optical_depth(medium, ray, seg.t0, seg.t1));
        if (T_view.max() < 1e-300) break;
    }
    return L;
}

}  // namespace pivol
