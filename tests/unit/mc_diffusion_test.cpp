// `mc-diffusion` (diffusion_tail.h): volpath whose walks end in diffusion after K scatterings.
// Beyond every path's length it is volpath itself; in an isotropic half-space its error against
// volpath falls as K grows (the tail serves fewer, deeper orders); in a forward-scattering one it
// agrees with volpath once walks hand over only deep inside; it never exceeds the white furnace.
#include <gtest/gtest.h>

#include "core/base/json_reader.h"
#include "tests/unit/light_segments_check.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/walk_end_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {

// A box of an isotropic, absorbing medium lit and seen along its normal, 3 x 3 diffusion
// lengths wide and 2 deep in red (sigma_tr = 0.55, 1.2, 1.7): far enough from its sides to be a
// half-space at the pixels seen (the middle fifth of its top).
Json half_space(const std::string& integrator) {
    return Json::parse(R"({
      "version": 1,
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "view_height": 2},
      "film": {"width": 8, "height": 8, "spp": 1024},
      "media": [{"name": "m", "type": "homogeneous", "sigma_a": [0.1, 0.5, 1.0], "sigma_s": [1, 1, 1]}],
      "shapes": [{"name": "slab", "type": "box", "min": [-5, -5, -4], "max": [5, 5, 0], "interior": "m"}],
      "lights": [{"type": "directional", "to_light": [0, 0, 1], "irradiance": [3.14159, 3.14159, 3.14159]}],
      "integrator": {"type": ")" +
                       integrator + R"(", "grid_resolution": 100}
    })");
}

Json without_grid_resolution(Json j) {
    j["integrator"].erase("grid_resolution");
    return j;
}

}  // namespace

TEST(McDiffusion, BeyondEveryPathsLengthItIsVolpath) {
    Json tail = half_space("mc-diffusion");
    tail["film"]["spp"] = 16;
    tail["integrator"]["mc_orders"] = 1000000;
    const Json walk = without_grid_resolution([&] {
        Json j = tail;
        j["integrator"] = {{"type", "volpath"}};
        return j;
    }());
    const Film a = render_film(prepare_scene(tail.dump()), 7), b = render_film(prepare_scene(walk.dump()), 7);
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) ASSERT_EQ(a.mean(x, y), b.mean(x, y)) << x << ", " << y;
}

// With walks handing over wherever they are after K scatterings (mc_depth 0). Measured here:
// BENCHMARKS.md, "mc-diffusion: volpath ending in diffusion (issue 11)", its last paragraph.
TEST(McDiffusion, IsotropicHalfSpaceApproachesVolpathAsOrdersGrow) {
    const Film reference = render_film(prepare_scene(without_grid_resolution([] {
                                                         Json j = half_space("volpath");
                                                         j["film"]["spp"] = 4096;
                                                         return j;
                                                     }())
                                                         .dump()));
    double last_error = k_infinity;
    for (const int K : {0, 4, 16}) {
        SCOPED_TRACE("K = " + std::to_string(K));
        Json j = half_space("mc-diffusion");
        j["integrator"]["mc_orders"] = K;
        j["integrator"]["mc_depth"] = 0;
        const Film f = render_film(prepare_scene(j.dump()), 3);
        const Estimate e = image_mean(f, 0), r = image_mean(reference, 0);
        const double error = std::abs(e.mean / r.mean - 1.0);
        const double noise = std::hypot(e.standard_error, r.standard_error) / r.mean;
        EXPECT_LT(error, last_error + 3.0 * noise);
        last_error = error;
        if (K == 16) {
            EXPECT_LT(error, 0.01 + 4.0 * noise);
        } else if (K == 4) {
            EXPECT_LT(error, 0.03 + 4.0 * noise);
        }
    }
}

// Under a forward-scattering medium's surface the similarity relation's field is too dark: walks
// handed over wherever they have made their K = 4 scatterings leave the half-space dark
// (measured: BENCHMARKS.md, "mc-diffusion: walks hand over only two transport mean free paths
// deep (issue 11)").
// Handed over only two transport mean free paths inside (the default) they agree with volpath.
TEST(McDiffusion, ForwardScatteringHalfSpaceMatchesVolpathWhenWalksHandOverDeep) {
    const Film reference = render_film(prepare_scene(forward_half_space({{"type", "volpath"}}).dump()));
    const Film f = render_film(prepare_scene(forward_half_space({{"type", "mc-diffusion"}}).dump()), 3);
    const Estimate e = image_mean(f, 0), r = image_mean(reference, 0);
    const double noise = std::hypot(e.standard_error, r.standard_error) / r.mean;
    EXPECT_LT(std::abs(e.mean / r.mean - 1.0), 0.02 + 4.0 * noise) << e.mean << " against " << r.mean;
}

// Albedo 1 under a uniform sky of 1: every pixel 1 (diffusion's share included, for an
// isotropic and a forward-scattering medium).
TEST(McDiffusion, NeverExceedsTheWhiteFurnace) {
    for (const double g : {0.0, 0.8}) {
        SCOPED_TRACE("g = " + std::to_string(g));
        const Json j = white_furnace(g, {{"type", "mc-diffusion"}, {"grid_resolution", 48}});
        const Film f = render_film(prepare_scene(j.dump()));
        const Estimate mean = image_mean(f, 0);
        EXPECT_LE(mean.mean, 1.0 + 4.0 * mean.standard_error);
        EXPECT_GT(mean.mean, 0.95);
        for (int y = 0; y < f.height(); ++y)
            for (int x = 0; x < f.width(); ++x)
                ASSERT_LE(f.mean(x, y).max(), 1.0 + 6.0 * std::sqrt(f.variance_of_mean(x, y).max()) + 1e-9)
                    << "pixel (" << x << ", " << y << ")";
    }
}

// Light segments (walk/volume_walk.h) are sent past the K-th vertex too: where the vertex they stand in
// for ends the walk, the tail's unscattered delta light is their MIS partner, weighted as
// next-event estimation would be. A forward-scattering sphere handing over after one scattering
// wherever the walk is, lit by a directional and a point light.
TEST(McDiffusion, LightSegmentsPastTheHandoverKeepTheMean) {
    const Json j =
        lit_forward_sphere({{"type", "mc-diffusion"}, {"mc_orders", 1}, {"mc_depth", 0}, {"grid_resolution", 32}});
    expect_segments_keep_the_mean_and_lower_the_variance(j, "mc-diffusion");
}
