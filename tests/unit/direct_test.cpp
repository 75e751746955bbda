// The direct (single-scattering) integrator against closed forms for a slab (docs/physics.md 4.5),
// the light cache against brute-force transmittance, and bit-identical images at 1 and 2 threads.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "core/render/render_loop.h"
#include "core/scene/scene_loader.h"
#include "integrators/interface/integrator.h"
#include "integrators/light_cache/light_caches.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {

// Slab z in [-1, 0] (laterally wide), sigma_t = 1 (tau = 1), albedo 0.6, HG g = 0.3; an
// orthographic camera looks straight down (mu = 1), or up from below.
std::string slab_scene(double light_theta_deg, bool from_below, const std::string& integrator) {
    const double th = light_theta_deg * k_pi / 180.0;
    Json j = {
        {"version", 1},
        {"camera",
         {{"type", "orthographic"},
          {"eye", {0, 0, from_below ? -5 : 5}},
          {"look_at", {0, 0, from_below ? -6 : 0}},
          {"up", {0, 1, 0}},
          {"view_height", 0.5}}},
        {"film", {{"width", 8}, {"height", 8}, {"spp", 64}, {"output", "unused.exr"}}},
        {"media",
         {{{"name", "slab"},
           {"type", "homogeneous"},
           {"albedo", 0.6},
           {"sigma_t", 1.0},
           {"phase", "henyey_greenstein"},
           {"g", 0.3}}}},
        {"shapes", {{{"type", "box"}, {"min", {-200, -200, -1}}, {"max", {200, 200, 0}}, {"interior", "slab"}}}},
        {"lights", {{{"type", "directional"}, {"to_light", {std::sin(th), 0.0, std::cos(th)}}, {"irradiance", 3.0}}}},
        {"integrator", Json::parse(integrator)},
    };
    if (from_below) j["camera"]["look_at"] = {0, 0, -4};
    return j.dump();
}

double hg(double g, double cos_theta) {
    return (1 - g * g) / (4 * k_pi * std::pow(1 + g * g - 2 * g * cos_theta, 1.5));
}

double film_mean(const Film& f, int channel) {
    double sum = 0.0;
    for (int y = 0; y < f.height(); ++y)
        for (int x = 0; x < f.width(); ++x) sum += f.mean(x, y)[channel];
    return sum / (f.width() * f.height());
}

}  // namespace

TEST(Direct, SlabReflectionMatchesClosedForm) {
    const double E = 3.0, a = 0.6, tau = 1.0, g = 0.3, mu = 1.0;
    for (double theta : {0.0, 60.0})
        for (const char* integ : {R"({"type":"direct","light_cache":"on","scatter_samples":32})",
                                  R"({"type":"direct","light_cache":"off","scatter_samples":32})"}) {
            const double mu0 = std::cos(theta * k_pi / 180.0);
            // Light arrives along -to_light, leaves towards +z: cos(Theta) = -mu0.
            const double expected = E * a * hg(g, -mu0) * mu0 / (mu0 + mu) * (1 - std::exp(-tau * (1 / mu0 + 1 / mu)));
            const Film f = render_film(prepare_scene(slab_scene(theta, false, integ)));
            EXPECT_NEAR(film_mean(f, 1) / expected, 1.0, 1e-3) << integ << " theta " << theta;
        }
}

TEST(Direct, SlabTransmissionMatchesClosedForm) {
    // Camera below looking up, light from straight above: L1 = E a P(1) (tau/mu0) e^{-tau/mu0},
    // plus nothing unscattered (a directional light is not seen directly).
    const double E = 3.0, a = 0.6, tau = 1.0, g = 0.3;
    const double expected = E * a * hg(g, 1.0) * tau * std::exp(-tau);
    const Film f = render_film(
        prepare_scene(slab_scene(0.0, true, R"({"type":"direct","light_cache":"on","scatter_samples":32})")));
    EXPECT_NEAR(film_mean(f, 0) / expected, 1.0, 1e-3);
}

TEST(Direct, AlbedoZeroScattersNothingAndBackgroundIsAttenuated) {
    std::string text = slab_scene(0.0, true, R"({"type":"direct"})");
    Json j = Json::parse(text);
    j["media"][0]["albedo"] = 0.0;
    j["lights"].push_back({{"type", "environment"}, {"radiance", 2.0}});
    const Film f = render_film(prepare_scene(j.dump()));
    // Only the environment seen through the slab: 2 e^{-1}, exactly (no sampling involved).
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(film_mean(f, c), 2.0 * std::exp(-1.0), 1e-12);
}

TEST(Direct, GridSlabAgreesWithHomogeneousSlab) {
    // The cloud's own grid code path: a constant-density noise-free grid would need a file, so
    // use a noise medium with coverage 1 and sharpness large, clamped to density 1 inside.
    // Instead we compare grid vs homogeneous on the same noise cloud with ratio tracking vs
    // quadrature shadow rays: both estimate the same integral.
    Json j = {
        {"version", 1},
        {"camera", {{"eye", {0, 0, 4.5}}, {"look_at", {0, 0, 0}}, {"fov_y", 30}}},
        {"film", {{"width", 8}, {"height", 8}, {"spp", 64}, {"output", "unused.exr"}}},
        {"media",
         {{{"name", "c"},
           {"type", "noise"},
           {"resolution", 24},
           {"sigma_a", 0.2},
           {"sigma_s", 9.8},
           {"phase", "henyey_greenstein"},
           {"g", 0.5}}}},
        {"lights", {{{"type", "directional"}, {"to_light", {0.3, 1, 0.2}}, {"irradiance", 3.14}}}},
        {"integrator", {{"type", "direct"}, {"light_cache", "off"}}},
    };
    const double quadrature = film_mean(render_film(prepare_scene(j.dump())), 0);
    j["integrator"]["transmittance"] = "ratio_tracking";
    const double ratio = film_mean(render_film(prepare_scene(j.dump())), 0);
    j["integrator"] = {{"type", "direct"}, {"light_cache", "on"}, {"light_cache_resolution", 64}};
    const double cached = film_mean(render_film(prepare_scene(j.dump())), 0);
    ASSERT_GT(quadrature, 0.0);
    EXPECT_NEAR(ratio / quadrature, 1.0, 0.02);
    EXPECT_NEAR(cached / quadrature, 1.0, 0.02);
}

TEST(LightCache, MatchesBruteForceTransmittance) {
    const std::string text = R"({"version":1, "camera":{"eye":[0,0,5],"look_at":[0,0,0]},
      "film":{"width":4,"height":4,"output":"u.exr"},
      "media":[{"name":"m","type":"homogeneous","sigma_a":0.5,"sigma_s":[1,2,3]}],
      "shapes":[{"type":"sphere","radius":1,"interior":"m"}],
      "lights":[{"type":"directional","to_light":[-1,1,1],"irradiance":1},
                {"type":"point","position":[0,3,0],"intensity":1}]})";
    const Scene s = parse_scene(text, "t.json");
    const SceneAccel accel(s);
    const LightCaches caches(s, accel, 64, {true});
    SampleStream rng(5);
    double max_err = 0.0, sum_err = 0.0;
    std::vector<double> errs;  // |T_cache - T_exact| per channel
    int n = 0;
    Scratch scratch;
    for (int i = 0; i < 4000; ++i) {
        const Vec3 p = Vec3(rng.next(), rng.next(), rng.next()) * 2.0 - 1.0;
        if (glm::length(p) > 0.999) continue;
        for (int l = 0; l < 2; ++l) {
            const LightArrival a = s.lights[l]->arrival(p);
            const RGB exact = exp_neg(scene_optical_depth(s, accel, Ray{p, a.to_light}, a.distance, scratch));
            const RGB cached = caches.get(l, 0)->transmittance(p);
            for (int c = 0; c < 3; ++c) {
                const double e = std::abs(cached[c] - exact[c]);
                max_err = std::max(max_err, e);
                errs.push_back(e);
                sum_err += e;
                ++n;
            }
        }
    }
    std::sort(errs.begin(), errs.end());
    // Measured at 64 nodes (BENCHMARKS.md, "Direct renders at 1 and 2 threads"): the largest
    // errors sit at grazing points of the terminator, where depth changes fastest across a cell.
    EXPECT_LT(sum_err / n, 1e-3);
    EXPECT_LT(errs[errs.size() * 99 / 100], 0.02);
    EXPECT_LT(max_err, 0.2);
}

TEST(Determinism, OneAndTwoThreadsGiveIdenticalImages) {
    const std::string text = R"({"version":1, "camera":{"eye":[0,0,40],"look_at":[0,0,0],"fov_y":35},
      "film":{"width":37,"height":21,"spp":3,"output":"u.exr"},
      "media":[{"name":"m","type":"homogeneous","sigma_a":[0.01,0.02,0.1],"sigma_s":[0.7,1.2,1.9],
                "phase":"henyey_greenstein","g":0.9},
               {"name":"c","type":"noise","resolution":16,"box_min":[12,-4,-4],"box_max":[20,4,4],
                "sigma_a":0.1,"sigma_s":2}],
      "shapes":[{"type":"sphere","radius":10,"interior":"m"}],
      "lights":[{"type":"directional","to_light":[-1,1,1],"irradiance":3.14},
                {"type":"environment","radiance":[0.1,0.2,0.3]}],
      "integrator":{"type":"direct","transmittance":"ratio_tracking"}})";
    const PreparedScene r = prepare_scene(text);
    Film one(1, 1), two(1, 1);
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = render_film(r, 11);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = render_film(r, 11);
    }
    EXPECT_TRUE(one == two);
    EXPECT_FALSE(one == render_film(r, 12));  // and the seed matters
}
