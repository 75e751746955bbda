// Dielectric boundaries in whole volpath renders against known answers: a thin glass slab's
// reflectance with its interreflections, energy conservation of clear glass, the white
// furnace through a refracting sphere, ior 1 as an index-matched boundary; shadow rays blocked
// by the interface; every other integrator through the same interfaces.
#include <gtest/gtest.h>

#include "accel/scene_transmittance.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {

const Json k_sky = {{"type", "environment"}, {"radiance", 1.0}};

Json dielectric(double ior) { return {{"type", "dielectric"}, {"ior", ior}}; }

// A wide slab of glass, z in [-0.1, 0.1], seen along -z by an orthographic camera, under a
// uniform sky of radiance 1; optionally a black plane behind it.
Json slab_scene(bool black_plane) {
    Json shapes = Json::array(
        {{{"type", "box"}, {"min", {-20, -20, -0.1}}, {"max", {20, 20, 0.1}}, {"material", dielectric(1.5)}}});
    if (black_plane)
        shapes.push_back({{"type", "box"},
                          {"min", {-30, -30, -2}},
                          {"max", {30, 30, -1.9}},
                          {"material", {{"type", "diffuse"}, {"reflectance", 0.0}}}});
    return {{"version", 1},
            {"camera", {{"type", "orthographic"}, {"eye", {0, 0, 5}}, {"look_at", {0, 0, 0}}, {"view_height", 1}}},
            {"film", {{"width", 32}, {"height", 32}, {"spp", 64}, {"output", "d.exr"}}},
            {"shapes", shapes},
            {"lights", {k_sky}},
            {"integrator", {{"type", "volpath"}}}};
}

// A sphere of radius 1 seen from +z under a uniform sky, its boundary `material`, and inside
// an isotropic medium of albedo 1 (or nothing).
Json sphere_scene(const Json& material, bool with_medium, const std::string& integrator = "volpath") {
    Json shape = {{"type", "sphere"}, {"center", {0, 0, 0}}, {"radius", 1.0}, {"material", material}};
    Json j = {{"version", 1},
              {"camera", {{"eye", {0, 0, 4}}, {"look_at", {0, 0, 0}}, {"fov_y", 35}}},
              {"film", {{"width", 16}, {"height", 16}, {"spp", 64}, {"output", "d.exr"}}},
              {"lights", {k_sky}},
              {"integrator", {{"type", integrator}}}};
    if (with_medium) {
        j["media"] = {{{"name", "white"}, {"type", "homogeneous"}, {"sigma_a", 0.0}, {"sigma_s", 2.0}}};
        shape["interior"] = "white";
    }
    j["shapes"] = {shape};
    return j;
}

// Every pixel's mean is `expected` within `sigmas` of its own standard error (pixels whose
// samples all agree must equal it to rounding), and so is the image mean.
void expect_every_pixel(const Film& f, double expected, double sigmas) {
    for (int c = 0; c < 3; ++c) {
        const Estimate e = image_mean(f, c);
        EXPECT_NEAR(e.mean, expected, sigmas * e.standard_error + 1e-9) << "image mean, channel " << c;
    }
    for (int y = 0; y < f.height(); ++y)
        for (int x = 0; x < f.width(); ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(f.mean(x, y)[c], expected, sigmas * std::sqrt(f.variance_of_mean(x, y)[c]) + 1e-9)
                    << "pixel (" << x << ", " << y << "), channel " << c;
}

}  // namespace

TEST(DielectricRender, SlabBeforeABlackPlaneReflectsWithItsInterreflections) {
    // Normal incidence: R = ((n-1)/(n+1))^2 at each face, and the light entering the slab
    // bounces between the faces: R_total = R + T^2 R / (1 - R^2) = 2R / (1 + R) = 0.0769 for
    // n = 1.5 (one face alone: 0.04). The black plane removes all light from behind.
    const double n = 1.5, R = (n - 1) * (n - 1) / ((n + 1) * (n + 1));
    const double R_total = R + (1 - R) * (1 - R) * R / (1 - R * R);
    const Film f = render_film(prepare_scene(slab_scene(true).dump()));
    for (int c = 0; c < 3; ++c) {
        const Estimate e = image_mean(f, c);
        // Each sample is 1 (the sky, seen in the mirror) or 0: binomial noise.
        const double se = std::sqrt(R_total * (1 - R_total) / (32.0 * 32.0 * 64.0));
        EXPECT_NEAR(e.mean, R_total, 4.5 * se) << c;
        EXPECT_GT(std::abs(e.mean - R), 10 * se);  // the interreflections are seen
    }
}

TEST(DielectricRender, ClearGlassConservesTheSky) {
    // Lossless glass under a uniform sky: whatever is reflected or transmitted is sky.
    expect_every_pixel(render_film(prepare_scene(slab_scene(false).dump())), 1.0, 6.0);
    expect_every_pixel(render_film(prepare_scene(sphere_scene(dielectric(1.5), false).dump())), 1.0, 6.0);
}

TEST(DielectricRender, InsideGlassTheSkyIsBrighterByTheIndexSquared) {
    // Radiance over n^2 is invariant along a lossless path (Veach 1997, sec. 5.2): inside glass
    // under a uniform sky of 1 every direction sees n^2, through the surface or after total
    // internal reflections.
    Json j = sphere_scene(dielectric(1.5), false);
    j["camera"] = {{"eye", {0.2, 0.1, 0}}, {"look_at", {0, 0, -1}}, {"fov_y", 120}};
    expect_every_pixel(render_film(prepare_scene(j.dump())), 1.5 * 1.5, 6.0);
}

TEST(DielectricRender, WhiteFurnaceThroughARefractingSphere) {
    expect_every_pixel(render_film(prepare_scene(sphere_scene(dielectric(1.35), true).dump())), 1.0, 6.0);
}

TEST(DielectricRender, IorOneRendersAsTheIndexMatchedBoundary) {
    Json lit = sphere_scene(dielectric(1.0), true);
    lit["media"][0]["sigma_a"] = 0.3;
    lit["lights"].push_back({{"type", "directional"}, {"to_light", {-1, 1, 1}}, {"irradiance", 3.0}});
    Json matched = lit;
    matched["shapes"][0].erase("material");
    const Film a = render_film(prepare_scene(lit.dump())), b = render_film(prepare_scene(matched.dump()));
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) ASSERT_EQ(a.mean(x, y), b.mean(x, y)) << x << ", " << y;
    // And so does a glass shape without interior: it is not there at all.
    Json empty = sphere_scene(dielectric(1.0), false);
    const Film e = render_film(prepare_scene(empty.dump()));
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) ASSERT_EQ(e.mean(x, y), RGB(1.0));
}

TEST(DielectricRender, ShadowRaysThroughTheInterfaceAreBlocked) {
    const Scene scene = parse_scene(sphere_scene(dielectric(1.35), true).dump(), "test.json");
    const SceneAccel accel(scene);
    SampleStream stream(1);
    Scratch scratch;
    const Ray inside{Vec3(0.0), Vec3(0, 0, 1)}, outside{Vec3(0, 0, 2), Vec3(0, 1, 0)};
    EXPECT_EQ(
        scene_transmittance(scene, accel, inside, k_infinity, TransmittanceMethod::ratio_tracking, stream, scratch),
        RGB(0.0));
    EXPECT_EQ(
        scene_transmittance(scene, accel, outside, k_infinity, TransmittanceMethod::ratio_tracking, stream, scratch),
        RGB(1.0));
    EXPECT_EQ(scene_optical_depth(scene, accel, inside, k_infinity, scratch), RGB(k_infinity));
    // Index-matched, the same ray inside sees the medium's optical depth out to the boundary.
    const Scene matched = parse_scene(sphere_scene(dielectric(1.0), true).dump(), "test.json");
    const SceneAccel matched_accel(matched);
    EXPECT_NEAR(scene_optical_depth(matched, matched_accel, inside, k_infinity, scratch)[0], 2.0, 1e-9);
}

// Every other integrator follows camera rays through interfaces with the same Fresnel choice
// (specular_chain.h): clear glass must give the same exact answers.
TEST(DielectricRender, EveryIntegratorRefractsClearGlassExactly) {
    const double n = 1.5, R = (n - 1) * (n - 1) / ((n + 1) * (n + 1));
    const double R_total = R + (1 - R) * (1 - R) * R / (1 - R * R);
    for (const std::string& name : integrator_names()) {
        SCOPED_TRACE(name);
        Json slab = slab_scene(true);
        slab["integrator"]["type"] = name;
        const Film f = render_film(prepare_scene(slab.dump()));
        const double se = std::sqrt(R_total * (1 - R_total) / (32.0 * 32.0 * 64.0));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(image_mean(f, c).mean, R_total, 4.5 * se) << c;
        expect_every_pixel(render_film(prepare_scene(sphere_scene(dielectric(1.5), false, name).dump())), 1.0, 6.0);
    }
}

// An optically thin sphere (radius 2 mean free paths) and a thick one (20). Diffusion is a model
// of thick media only: in the thin sphere it sends out more than the sky, behind the dielectric
// and an index-matched boundary alike (measured: BENCHMARKS.md, "Grid diffusion (issue 11: a
// diffusion solve over the object's volume)"), so it is held to the thick one.
TEST(DielectricRender, NoIntegratorExceedsTheWhiteFurnaceThroughARefractingSphere) {
    for (const std::string& name : integrator_names())
        for (const double sigma_s : {2.0, 20.0}) {
            if (name == "diffusion" && sigma_s < 20.0) continue;
            SCOPED_TRACE(name + ", sigma_s " + std::to_string(sigma_s));
            Json j = sphere_scene(dielectric(1.35), true, name);
            j["media"][0]["sigma_s"] = sigma_s;
            // Its solve's resolution sets how close the tail comes, not whether it exceeds 1.
            if (name == "mc-diffusion") j["integrator"]["grid_resolution"] = 48;
            const Film f = render_film(prepare_scene(j.dump()));
            const Estimate mean = image_mean(f, 0);
            EXPECT_LE(mean.mean, 1.0 + 4.0 * mean.standard_error);
            for (int y = 0; y < f.height(); ++y)
                for (int x = 0; x < f.width(); ++x)
                    ASSERT_LE(f.mean(x, y).max(), 1.0 + 6.0 * std::sqrt(f.variance_of_mean(x, y).max()) + 1e-9)
                        << "pixel (" << x << ", " << y << ")";
        }
}

// Single scattering inside glass, where the medium barely scatters twice: `direct` (a sun by
// manifold NEE, a sky by phase directions through the interface) must agree with volpath, which
// gathers every order. Light that scatters once is trapped by internal reflection and scatters
// again more than in the open (about 1.6 times the albedo in relative terms here), so the sun's
// medium has albedo 0.005; the sky's 0.05, as its single scattering is seen beside the sky
// transmitted through the sphere. An orthographic view of the sphere's middle: every pixel
// looks into the medium.
TEST(DielectricRender, DirectMatchesVolpathInsideGlassWhereSingleScatteringIsAll) {
    Json sky = sphere_scene(dielectric(1.35), true);
    sky["camera"] = {{"type", "orthographic"}, {"eye", {0, 0, 4}}, {"look_at", {0, 0, 0}}, {"view_height", 0.8}};
    sky["media"][0]["phase"] = "henyey_greenstein";
    sky["media"][0]["g"] = 0.6;
    sky["film"]["spp"] = 256;
    Json sun = sky;
    sky["media"][0]["sigma_s"] = 0.05;
    sky["media"][0]["sigma_a"] = 0.95;
    sun["media"][0]["sigma_s"] = 0.005;
    sun["media"][0]["sigma_a"] = 0.995;
    sun["lights"] = {{{"type", "directional"}, {"to_light", {-1, 1, 1}}, {"irradiance", 100.0}}};
    for (const Json& scene : {sun, sky}) {
        Json direct = scene;
        direct["integrator"]["type"] = "direct";
        const Film v = render_film(prepare_scene(scene.dump())), d = render_film(prepare_scene(direct.dump()));
        for (int c = 0; c < 3; ++c) {
            const Estimate ev = image_mean(v, c), ed = image_mean(d, c);
            const double se = std::hypot(ev.standard_error, ed.standard_error);
            EXPECT_NEAR(ed.mean, ev.mean, 4.5 * se + 0.01 * ev.mean) << scene["lights"].dump() << ", channel " << c;
        }
    }
}

TEST(DielectricRender, LightCachesAreRefusedInsideDielectricScenes) {
    Json j = sphere_scene(dielectric(1.35), true, "direct");
    j["integrator"]["light_cache"] = "on";
    try {
        prepare_scene(j.dump());
        ADD_FAILURE() << "a light cache was built across a dielectric";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("test.json: /integrator/light_cache: on: a light cache holds straight"),
                  std::string::npos)
            << e.what();
    }
}
