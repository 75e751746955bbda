// Zero-variance (Dwivedi) guiding of volpath's walks (integrators/walk/zero_variance_guide.h,
// docs/physics.md 3.2): the eigenvalue against its equation and a published value, the guided
// direction sampler against its own density by chi-square, and walks guided and not agreeing
// on a sphere where the guide steers hard, with shorter walks. The exact answers that volpath
// meets with guiding at its default (the H-function half-space, van de Hulst's slab, the
// adding-doubling slabs) are in volpath_test.cpp.
#include <gtest/gtest.h>

#include "core/base/rng.h"
#include "core/base/stats.h"
#include "integrators/walk/zero_variance_guide.h"
#include "tests/unit/chi2.h"
#include "tests/unit/render_harness.h"

using namespace pivol;
using namespace pivol::test;

TEST(ZeroVariance, EigenvalueSolvesTheDispersionRelation) {
    // albedo nu_0 / 2 ln((nu_0 + 1)/(nu_0 - 1)) = 1 (Case and Zweifel 1967).
    for (double albedo : {0.3, 0.5, 0.68, 0.9, 0.99, 0.9999}) {
        const double nu = 1.0 / dwivedi_inverse_eigenvalue(albedo);
        EXPECT_NEAR(albedo * nu / 2.0 * std::log((nu + 1.0) / (nu - 1.0)), 1.0, 1e-9) << albedo;
    }
    // Case and Zweifel's table: nu_0 = 1.90320 at albedo 0.9.
    EXPECT_NEAR(1.0 / dwivedi_inverse_eigenvalue(0.9), 1.90320, 2e-5);
    // Towards albedo 1 the diffusion limit nu_0 = 1 / sqrt(3 (1 - albedo)).
    EXPECT_NEAR(dwivedi_inverse_eigenvalue(1.0 - 1e-6), std::sqrt(3e-6), 1e-8);
    EXPECT_EQ(dwivedi_inverse_eigenvalue(1.0), 0.0);
}

TEST(ZeroVariance, GuideSteersByTheHighestAlbedoAndNotWhereItIsNearOne) {
    // Skin (g = 0.8): red's albedo, the highest, steers; the guide is that of grey red skin.
    const PhaseFunction hg(HenyeyGreensteinPhase{0.8});
    const ZeroVarianceGuide skin({{0.032, 0.17, 0.48}, {3.7, 4.4, 5.05}}, hg);
    const ZeroVarianceGuide red({{0.032, 0.032, 0.032}, {3.7, 3.7, 3.7}}, hg);
    EXPECT_FALSE(skin.inert());
    EXPECT_EQ(skin.tilt(), red.tilt());
    EXPECT_EQ(skin.stretch(), red.stretch());
    EXPECT_GT(skin.stretch(), 0.0);
    EXPECT_LT(skin.stretch(), 1.0);  // the stretched extinction stays positive
    EXPECT_LE(skin.tilt(), 0.9);
    // Isotropic scattering: the tilt is Dwivedi's 1 / nu_0 itself, and so is the stretch.
    const ZeroVarianceGuide iso({{0.1, 0.1, 0.1}, {0.9, 0.9, 0.9}}, PhaseFunction(IsotropicPhase{}));
    EXPECT_NEAR(iso.tilt(), 1.0 / 1.90320, 1e-4);
    EXPECT_NEAR(iso.stretch(), 1.0 / 1.90320, 1e-4);
    // Skim milk's albedo (0.9998, g = 0.9): the guide would change almost nothing.
    EXPECT_TRUE(
        ZeroVarianceGuide({{0.0024, 0.0024, 0.0024}, {12.2, 12.2, 12.2}}, PhaseFunction(HenyeyGreensteinPhase{0.9}))
            .inert());
}

TEST(ZeroVariance, ChiSquareOfTheGuidedDirectionSampler) {
    const Vec3 to_surface = glm::normalize(Vec3(0.3, -0.4, 0.8));
    int tests = 0, k = 0;
    const std::vector<PhaseFunction> phases = {
        PhaseFunction(IsotropicPhase{}), PhaseFunction(HenyeyGreensteinPhase{0.8}),
        PhaseFunction(HenyeyGreensteinPhase{-0.5}), PhaseFunction(GaussianPhase(0.6))};
    for (const PhaseFunction& phase : phases)
        for (double albedo : {0.6, 0.95}) {
            const ZeroVarianceGuide guide({RGB(1.0 - albedo), RGB(albedo)}, phase);
            for (const Vec3& w_in : {to_surface, -to_surface, glm::normalize(Vec3(1, 0.2, 0))}) {
                SampleStream s(500 + k++);
                const auto r = chi2_direction_test(
                    [&](int) { return guide.sample_direction(w_in, to_surface, s); },
                    [&](const Vec3& w) { return phase.eval(w_in, w) * guide.direction_ratio(w_in, w, to_surface); },
                    w_in, 100000);
                ++tests;
                EXPECT_GT(r.p_value, 1e-3 / 24)
                    << "g " << phase.mean_cosine() << " albedo " << albedo << " dof " << r.dof << "\n"
                    << r.table;
            }
        }
    EXPECT_EQ(tests, 24);
}

TEST(ZeroVariance, ChiSquareDetectsADensityWithoutTheTilt) {
    // The test has power: guided samples judged against the phase function alone must fail.
    const PhaseFunction phase(HenyeyGreensteinPhase{0.5});
    const ZeroVarianceGuide guide({RGB(0.4), RGB(0.6)}, phase);
    const Vec3 w_in(0, 0, 1), to_surface(1, 0, 0);
    SampleStream s(7);
    const auto r = chi2_direction_test([&](int) { return guide.sample_direction(w_in, to_surface, s); },
                                       [&](const Vec3& w) { return phase.eval(w_in, w); }, w_in, 100000);
    EXPECT_LT(r.p_value, 1e-6);
}

namespace {
// A sphere of skin-like, strongly absorbing blue (the guide steers hardest there) lit from
// behind by a directional light and from the front by a point light and the sky.
Json guided_sphere_scene(const std::string& zero_variance, const Json& phase) {
    Json medium = {{"name", "m"}, {"type", "homogeneous"}, {"sigma_a", {0.2, 1.0, 3.0}}, {"sigma_s", {9.0, 8.0, 6.0}}};
    medium.update(phase);
    return {{"version", 1},
            {"camera", {{"eye", {0, 0, 4}}, {"look_at", {0, 0, 0}}, {"fov_y", 30}}},
            {"film", {{"width", 12}, {"height", 12}, {"spp", 256}, {"output", "u.exr"}}},
            {"media", {medium}},
            {"shapes", {{{"type", "sphere"}, {"radius", 1.0}, {"interior", "m"}}}},
            {"lights",
             {{{"type", "directional"}, {"to_light", {0.2, 0.3, -1}}, {"irradiance", 3.0}},
              {{"type", "point"}, {"position", {-1.5, 0.5, 1.5}}, {"intensity", 1.0}},
              {{"type", "environment"}, {"radiance", {0.2, 0.3, 0.5}}}}},
            {"integrator", {{"type", "volpath"}, {"zero_variance", zero_variance}}}};
}
}  // namespace

// The one-sample MIS of guided and classical sampling keeps the image's expectation: a weight
// left out (the classical half of the density, or the direction's tilt) moves the means by far
// more than their noise. Guided walks return to the surface sooner: fewer rays per sample.
TEST(ZeroVariance, GuidedWalksKeepTheMeanAndAreShorter) {
    const std::vector<Json> phases = {{{"phase", "isotropic"}}, {{"phase", "henyey_greenstein"}, {"g", 0.7}}};
    for (const Json& phase : phases) {
        reset_counters();
        const Film on = render_film(prepare_scene(guided_sphere_scene("on", phase).dump()), 3);
        const uint64_t rays_on = total_counters().rays;
        reset_counters();
        const Film off = render_film(prepare_scene(guided_sphere_scene("off", phase).dump()), 4);
        const uint64_t rays_off = total_counters().rays;
        for (int c = 0; c < 3; ++c) {
            const Estimate a = image_mean(on, c), b = image_mean(off, c);
            EXPECT_NEAR(a.mean, b.mean, 4 * std::hypot(a.standard_error, b.standard_error))
                << phase.dump() << " channel " << c;
            EXPECT_LT(a.standard_error, 0.02 * a.mean) << phase.dump() << " channel " << c;
            std::printf("%s channel %d: %.5f +- %.5f guided, %.5f +- %.5f classical\n", phase.dump().c_str(), c, a.mean,
                        a.standard_error, b.mean, b.standard_error);
        }
        std::printf("%s: rays guided / classical %.3f\n", phase.dump().c_str(), double(rays_on) / rays_off);
        EXPECT_LT(rays_on, 0.95 * rays_off) << phase.dump();
    }
}
