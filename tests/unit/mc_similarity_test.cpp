// `mc-similarity` (walk/similarity_tail.h): volpath whose walks go on in the delta-Eddington
// medium after K exact scatterings. The reduced medium keeps the similarity relation's invariants;
// beyond every path's length the integrator is volpath itself; albedo 1 under a sky of 1 stays
// 1 (the tail's environment light and its MIS weight); the light segments before the handover
// keep the mean; in a forward-scattering half-space it agrees with volpath; where no medium has a
// reduced form it is volpath.
#include <gtest/gtest.h>

#include "core/base/json_reader.h"
#include "core/media/constant_density.h"
#include "core/media/delta_eddington.h"
#include "tests/unit/light_segments_check.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/walk_end_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {

Medium homogeneous(PhaseFunction phase) {
    return Medium("m", phase, Coefficients{RGB(0.03, 0.2, 0.5), RGB(3.7, 4.4, 5.0)},
                  std::make_shared<ConstantDensity>());
}

// The scene rendered by its integrator and by volpath (same seed) gives the same image, bit for bit.
void expect_volpaths_image(const Json& scene) {
    Json walk = scene;
    walk["integrator"] = {{"type", "volpath"}};
    const Film a = render_film(prepare_scene(scene.dump()), 7), b = render_film(prepare_scene(walk.dump()), 7);
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) ASSERT_EQ(a.mean(x, y), b.mean(x, y)) << x << ", " << y;
}

}  // namespace

TEST(DeltaEddington, KeepsTheReducedScatteringAndTheFirstMoment) {
    for (const double g : {0.3, 0.8, 0.95}) {
        SCOPED_TRACE("g = " + std::to_string(g));
        const Medium m = homogeneous(PhaseFunction(HenyeyGreensteinPhase{g}));
        const std::optional<Medium> r = delta_eddington(m);
        ASSERT_TRUE(r.has_value());
        const double g_star = r->phase().mean_cosine(), f = 1.0 - r->unit().sigma_s.r / m.unit().sigma_s.r;
        EXPECT_NEAR(f, g * g, 1e-12);
        EXPECT_NEAR(f + (1.0 - f) * g_star, g, 1e-12);  // the delta counted: the first moment
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(r->reduced_sigma_s()[c], m.reduced_sigma_s()[c], 1e-12);
            EXPECT_EQ(r->unit().sigma_a[c], m.unit().sigma_a[c]);
        }
    }
    EXPECT_FALSE(delta_eddington(homogeneous(PhaseFunction(IsotropicPhase{}))).has_value());
    EXPECT_FALSE(delta_eddington(homogeneous(PhaseFunction(HenyeyGreensteinPhase{-0.3}))).has_value());
}

TEST(McSimilarity, BeyondEveryPathsLengthItIsVolpath) {
    Json tail = forward_half_space({{"type", "mc-similarity"}, {"similarity_orders", 1000000}});
    tail["film"]["spp"] = 16;
    expect_volpaths_image(tail);
}

// An isotropic medium has no reduced form: nothing is served, and the image is volpath's.
TEST(McSimilarity, WhereNothingIsServedItIsVolpath) {
    Json tail = forward_half_space({{"type", "mc-similarity"}, {"similarity_depth", 0}});
    tail["film"]["spp"] = 16;
    tail["media"][0]["g"] = 0.0;
    expect_volpaths_image(tail);
}

// Albedo 1 under a uniform sky of 1: every pixel 1, also where every walk goes on in the reduced
// medium from its first vertex (the sky's sampled half there, and the MIS weight of the tail's
// first ray, which must be the real phase function's).
TEST(McSimilarity, KeepsTheWhiteFurnace) {
    for (const int K : {0, 2}) {
        SCOPED_TRACE("K = " + std::to_string(K));
        const Json j =
            white_furnace(0.8, {{"type", "mc-similarity"}, {"similarity_depth", 0}, {"similarity_orders", K}});
        const Film f = render_film(prepare_scene(j.dump()));
        const Estimate mean = image_mean(f, 0);
        EXPECT_NEAR(mean.mean, 1.0, 4.0 * mean.standard_error + 1e-9);
        for (int y = 0; y < f.height(); ++y)
            for (int x = 0; x < f.width(); ++x)
                ASSERT_NEAR(f.mean(x, y).max(), 1.0, 6.0 * std::sqrt(f.variance_of_mean(x, y).max()) + 1e-9)
                    << "pixel (" << x << ", " << y << ")";
    }
}

// The vertex before the handover sends light segments through the real medium; the tail adds
// the rest of its reduced light (E T* less the segments' share of E T). A weight left out or
// counted twice moves the mean (leaving out the segments' share: by 1.5 %, 6 standard errors at
// this sample count). A sphere handing over after one scattering wherever the walk
// is, lit by a directional and a point light.
TEST(McSimilarity, LightSegmentsBeforeTheHandoverKeepTheMean) {
    Json j = lit_forward_sphere({{"type", "mc-similarity"}, {"similarity_orders", 1}, {"similarity_depth", 0}});
    j["film"]["spp"] = 4096;
    expect_segments_keep_the_mean_and_lower_the_variance(j, "mc-similarity");
}

// At its defaults (handing over one transport mean free path inside) the half-space's
// reflectance is volpath's within 1.5 % (measured on the shipped scenes: BENCHMARKS.md,
// "mc-similarity").
TEST(McSimilarity, ForwardScatteringHalfSpaceMatchesVolpath) {
    const Film reference = render_film(prepare_scene(forward_half_space({{"type", "volpath"}}).dump()));
    const Film f = render_film(prepare_scene(forward_half_space({{"type", "mc-similarity"}}).dump()), 3);
    const Estimate e = image_mean(f, 0), r = image_mean(reference, 0);
    const double noise = std::hypot(e.standard_error, r.standard_error) / r.mean;
    EXPECT_LT(std::abs(e.mean / r.mean - 1.0), 0.015 + 4.0 * noise) << e.mean << " against " << r.mean;
}
