// Rough dielectric boundaries in whole renders: a rough glass sphere around a non-absorbing
// medium in a white furnace keeps all but the single-scattering microfacet model's loss, a
// nearly smooth one renders as the smooth one, delta lights reach the inside through the rough
// interface's own next-event estimation, and every integrator renders it.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {

// A glass sphere of radius 1 (ior 1.5, `roughness`) seen from +z, holding an isotropic medium
// of albedo `albedo`, under `light` (JSON).
Json sphere_scene(double roughness, const Json& light, double albedo = 1.0, const std::string& integrator = "volpath") {
    return {{"version", 1},
            {"camera", {{"eye", {0, 0, 4}}, {"look_at", {0, 0, 0}}, {"fov_y", 35}}},
            {"film", {{"width", 16}, {"height", 16}, {"spp", 64}, {"output", "d.exr"}}},
            {"media", {{{"name", "m"}, {"type", "homogeneous"}, {"albedo", albedo}, {"sigma_t", 2.0}}}},
            {"shapes",
             {{{"type", "sphere"},
               {"center", {0, 0, 0}},
               {"radius", 1.0},
               {"interior", "m"},
               {"material", {{"type", "dielectric"}, {"ior", 1.5}, {"roughness", roughness}}}}}},
            {"lights", {light}},
            {"integrator", {{"type", integrator}}}};
}

const Json k_furnace = {{"type", "environment"}, {"radiance", 1.0}};

// The sphere's pixels (the image's middle): their mean.
double sphere_mean(const Film& f) {
    double sum = 0.0;
    int n = 0;
    for (int y = 5; y < 11; ++y)
        for (int x = 5; x < 11; ++x, ++n) sum += f.mean(x, y).g;
    return sum / n;
}

}  // namespace

// In a white furnace a lossless object is invisible (every pixel 1). The microfacet model loses
// what would scatter between facets again, more at higher roughness (rough_dielectric_test.cpp),
// and never adds light.
TEST(RoughDielectricRender, WhiteFurnaceLosesOnlyTheMicrofacetModelsShare) {
    double previous = 1.0;
    for (const double roughness : {0.3, 0.7, 1.0}) {
        const Film f = render_film(prepare_scene(sphere_scene(roughness, k_furnace).dump()));
        const double mean = sphere_mean(f);
        EXPECT_LT(mean, 1.0) << roughness;
        EXPECT_LT(mean, previous + 0.01) << roughness;
        // The losses measured (docs/physics.md 11.1): 0.95, 0.58, 0.36 of the light kept; light
        // inside meets the interface several times, losing the model's share each time.
        EXPECT_GT(mean, roughness < 0.5 ? 0.9 : 0.3) << roughness;
        previous = mean;
    }
}

// Under an environment, a barely rough sphere renders as the smooth one (within noise).
TEST(RoughDielectricRender, NearlySmoothIsTheSmoothInterface) {
    const Json sky = {{"type", "environment"}, {"file", "sky_preetham.exr"}, {"scale", 0.03}};
    const std::string scenes = std::string(PIVOL_SOURCE_DIR) + "/scenes/x.json";
    const Film smooth = render_film(prepare_scene(sphere_scene(0.0, sky, 0.9).dump(), scenes));
    const Film rough = render_film(prepare_scene(sphere_scene(0.05, sky, 0.9).dump(), scenes));
    const Estimate a = image_mean(smooth, 1), b = image_mean(rough, 1);
    EXPECT_NEAR(b.mean / a.mean, 1.0, 0.03) << a.mean << " " << b.mean;
}

// The rough-interface segments (volpath's rough_segments) change the estimate's noise, not its
// mean: a sun through a slightly rough sphere, on and off, the same image mean within the noise,
// and on, far less variance (the sparkles of light found only where a path's own direction meets
// the narrow transmission lobe).
TEST(RoughDielectricRender, RoughSegmentsKeepTheMeanAndTakeTheSparkles) {
    const Json sun = {{"type", "directional"}, {"to_light", {0.3, 0.5, 1.0}}, {"irradiance", 3.0}};
    Json scene = sphere_scene(0.3, sun, 0.95);
    scene["film"]["spp"] = 32;
    auto render = [&](const char* segments) {
        Json s = scene;
        s["integrator"]["rough_segments"] = segments;
        return render_film(prepare_scene(s.dump()));
    };
    const Film on = render("on"), off = render("off");
    double variance_on = 0.0, variance_off = 0.0;
    for (int y = 0; y < on.height(); ++y)
        for (int x = 0; x < on.width(); ++x) {
            variance_on += on.variance_of_mean(x, y).g;
            variance_off += off.variance_of_mean(x, y).g;
        }
    for (int c = 0; c < 3; ++c) {
        const Estimate a = image_mean(on, c), b = image_mean(off, c);
        EXPECT_NEAR(a.mean, b.mean, 4.0 * std::hypot(a.standard_error, b.standard_error)) << "channel " << c;
    }
    EXPECT_LT(variance_on, 0.5 * variance_off);
}

// A directional light reaches the medium inside only through the rough interface's own
// next-event estimation (shadow rays from inside end at it): the inside glows, in every
// integrator (the view-ray integrators light it through the macro surface's refraction).
TEST(RoughDielectricRender, DeltaLightsReachTheInsideInEveryIntegrator) {
    const Json sun = {{"type", "directional"}, {"to_light", {0.3, 0.5, 1.0}}, {"irradiance", 3.0}};
    for (const char* integrator :
         {"volpath", "mc-diffusion", "direct", "mc-raymarch", "pi-wkb", "hybrid", "diffusion"}) {
        Json scene = sphere_scene(0.5, sun, 0.95, integrator);
        scene["film"]["spp"] = 4;
        const Film f = render_film(prepare_scene(scene.dump()));
        const double mean = sphere_mean(f);
        EXPECT_TRUE(std::isfinite(mean)) << integrator;
        EXPECT_GT(mean, 0.05) << integrator;
    }
}
