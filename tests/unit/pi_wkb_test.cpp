// pi-wkb pieces against docs/physics.md section 6: MPP geometry (slerp end points, arc of radius
// S/theta in a homogeneous medium, straight through empty space, theta = pi finite and
// deterministic), albedo 0 gives no multiple scattering, stiff optical depth stays finite,
// and the angular table agrees with its closed form.
#include <gtest/gtest.h>

#include "core/scene/camera.h"
#include "core/scene/lights/directional_light.h"
#include "core/scene/lights/point_light.h"
#include "core/scene/scene_loader.h"
#include "integrators/multiple_scattering/ms_phase.h"
#include "integrators/pi_wkb/mpp.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

TEST(Mpp, DirectionTurnsUniformlyFromViewToLight) {
    const Vec3 from = glm::normalize(Vec3(0.2, -0.3, -1)), to = glm::normalize(Vec3(-1, 1, 1));
    const MppDirection dir(from, to);
    EXPECT_NEAR(glm::length(dir.at(0.0) - from), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(dir.at(1.0) - to), 0.0, 1e-12);
    for (double t : {0.1, 0.37, 0.8}) {
        EXPECT_NEAR(glm::length(dir.at(t)), 1.0, 1e-12);
        EXPECT_NEAR(angle_between(from, dir.at(t)), t * dir.angle(), 1e-9);
    }
    // Opposite directions: a deterministic, finite half turn.
    const MppDirection back(Vec3(0, 0, 1), Vec3(0, 0, -1));
    for (double t : {0.0, 0.25, 0.5, 1.0}) {
        ASSERT_TRUE(is_finite(back.at(t)));
        EXPECT_NEAR(glm::length(back.at(t)), 1.0, 1e-12);
        EXPECT_EQ(back.at(t), MppDirection(Vec3(0, 0, 1), Vec3(0, 0, -1)).at(t));
    }
    EXPECT_NEAR(glm::dot(back.at(1.0), Vec3(0, 0, -1)), 1.0, 1e-12);
    // Equal directions: straight.
    EXPECT_EQ(MppDirection(from, from).at(0.5), from);
}

namespace {
// A non-absorbing homogeneous ball of radius 100 around the origin: room for MPPs to turn.
Scene wide_medium(double sigma_s) {
    Scene s;
    s.media.push_back(homogeneous_medium("m", RGB(0.0), RGB(sigma_s)));
    add_bounded_shape(s, sphere_shape(Vec3(0), 100.0), 0);
    return s;
}
}  // namespace

TEST(Mpp, HomogeneousPathIsAnArcOfRadiusSOverTheta) {
    const Scene s = wide_medium(2.0);
    const SceneAccel accel(s);
    const Vec3 from(0, 0, -1), to = glm::normalize(Vec3(1, 0, 0.2));
    const MppDirection dir(from, to);
    const double total_depth = 3.0;  // l_tot = 6 at sigma_s = 2; S = 3 units of length
    std::vector<Vec3> points;
    MppMarchParams params;
    params.dl = 0.01;
    params.max_step = 0.5;
    Scratch scratch;
    march_mpp(s, accel, 0, Vec3(0), dir, total_depth, 2.0, params, scratch, [&](const MppStep& st) {
        if (st.depth < total_depth) points.push_back(st.x);
        return st.depth < total_depth + 1.0;
    });
    ASSERT_GT(points.size(), 50u);
    // The arc starts at the origin along `from` and turns towards `to` in their plane, so its
    // centre is at R * (the unit vector in that plane perpendicular to `from`, towards `to`).
    const double R = total_depth / dir.angle();
    const Vec3 towards = glm::normalize(to - glm::dot(to, from) * from);
    const Vec3 centre = R * towards;
    for (const Vec3& p : points) EXPECT_NEAR(glm::length(p - centre), R, 2e-3 * R);
}

TEST(Mpp, StraightThroughEmptySpace) {
    // A noise cloud whose density is zero near its box faces: there the path must not turn.
    Scene s = parse_scene(
        R"({"version":1,"camera":{"eye":[0,0,5],"look_at":[0,0,0]},"film":{"width":2,"height":2,"output":"u.exr"},
      "media":[{"name":"c","type":"noise","resolution":16,"sigma_a":0,"sigma_s":10}]})",
        "t.json");
    const SceneAccel accel(s);
    const MppDirection dir(Vec3(0, 0, -1), Vec3(1, 0, 0));
    std::vector<MppStep> steps;
    MppMarchParams params;
    params.max_step = 0.01;
    Scratch scratch;
    march_mpp(s, accel, 0, Vec3(0.3, 0.2, 0.99), dir, 1.0, 10.0, params, scratch, [&](const MppStep& st) {
        steps.push_back(st);
        return st.x.z > 0.91;  // stay inside the empty shell |z| > 0.9
    });
    ASSERT_GT(steps.size(), 3u);
    for (const MppStep& st : steps) {
        EXPECT_EQ(st.depth, 0.0);
        EXPECT_NEAR(st.x.x, 0.3, 1e-12);
    }
}

namespace {
Json pi_scene(double albedo, double sigma_t, double radius) {
    return {{"version", 1},
            {"camera", {{"eye", {0, 0, 3 * radius}}, {"look_at", {0, 0, 0}}, {"fov_y", 40}}},
            {"film", {{"width", 6}, {"height", 6}, {"spp", 2}, {"output", "u.exr"}}},
            {"media",
             {{{"name", "m"},
               {"type", "homogeneous"},
               {"albedo", albedo},
               {"sigma_t", sigma_t},
               {"phase", "henyey_greenstein"},
               {"g", 0.9}}}},
            {"shapes", {{{"type", "sphere"}, {"radius", radius}, {"interior", "m"}}}},
            {"lights",
             {{{"type", "directional"}, {"to_light", {-1, 1, 1}}, {"irradiance", 3.14}},
              {{"type", "environment"}, {"radiance", 0.3}}}},
            {"integrator", {{"type", "pi-wkb"}}}};
}
}  // namespace

TEST(PiWkb, AlbedoZeroHasNoMultipleScattering) {
    Json j = pi_scene(0.0, 2.0, 1.0);
    const Film pi = render_film(prepare_scene(j.dump()));
    j["integrator"] = {{"type", "direct"}, {"env_samples", 0}};
    const Film direct = render_film(prepare_scene(j.dump()));
    EXPECT_TRUE(pi == direct);
}

TEST(PiWkb, StiffOpticalDepthStaysFinite) {
    // sigma_t * diameter = 1e4 with albedo 1: l reaches the cap; no NaN, no Inf, no overflow.
    const Film f = render_film(prepare_scene(pi_scene(1.0, 5e3, 1.0).dump()));
    for (float v : f.mean_rgb()) {
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GE(v, 0.0f);
    }
    EXPECT_GT(image_mean(f, 1).mean, 0.0);
}

TEST(PiWkb, AngularTableMatchesClosedForm) {
    const MsAngularTable table(PhaseFunction(HenyeyGreensteinPhase{0.85}));
    for (double ell : {1e-3, 0.3, 2.0, 20.0, 300.0})
        for (double c : {-0.9, 0.0, 0.5, 0.95, 1.0})
            EXPECT_NEAR(table.eval(c, ell) / poisson_hg_mixture(0.85, 1, c, ell), 1.0, 2e-2) << ell << " " << c;
    // Isotropic media: C = 1/(4 pi).
    EXPECT_DOUBLE_EQ(MsAngularTable(PhaseFunction(IsotropicPhase{})).eval(0.3, 5.0), k_inv_4pi);
}

// The paper's direction set (angular = sampled) and the closed form agree for the exact
// mixture; for eq. 12 the sampled set agrees with the dense numeric convolution. Compared
// where C matters: relative to C's value at the same l in the forward direction.
TEST(PiWkb, SampledDirectionsAgreeWithTheTable) {
    for (const double g : {0.5, 0.95})
        for (const MsPhaseMode mode : {MsPhaseMode::exact, MsPhaseMode::paper}) {
            const PhaseFunction hg(HenyeyGreensteinPhase{g});
            const MsAngularTable table(hg, mode, MsAngularMode::table), sampled(hg, mode, MsAngularMode::sampled);
            for (double ell : {1e-3, 0.3, 2.0, 20.0, 300.0}) {
                const double scale = table.eval(1.0, ell);
                for (double c : {-0.9, 0.0, 0.5, 0.9, 0.99, 1.0})
                    EXPECT_NEAR(sampled.eval(c, ell), table.eval(c, ell), 0.03 * scale)
                        << "g " << g << (mode == MsPhaseMode::paper ? " paper" : " exact") << " l " << ell << " cos "
                        << c;
            }
        }
}

// The numeric convolution of the exact mixture reproduces its closed form (the quadrature
// itself is right, so the paper mode's table can be trusted).
TEST(PiWkb, NumericConvolutionMatchesTheClosedForm) {
    const MultipleScatteringPhase ms(PhaseFunction(HenyeyGreensteinPhase{0.85}), MsPhaseMode::exact);
    for (double ell : {1e-3, 0.3, 2.0, 20.0})
        for (double c : {-0.5, 0.5, 0.95, 1.0}) {
            const double exact = poisson_hg_mixture(0.85, 1, c, ell);
            EXPECT_NEAR(MsConvolutionByDirections(ms.at_depth(ell), ms.mean_cosine(ell), ms.single(), 1024)(c), exact,
                        0.01 * poisson_hg_mixture(0.85, 1, 1.0, ell))
                << ell << " " << c;
        }
}

TEST(PiWkb, RotatingSceneLightAndCameraTogetherLeavesTheImage) {
    const Json base = pi_scene(0.95, 3.0, 1.0);
    const Mat4 rot = glm::rotate(Mat4(1.0), 0.7, glm::normalize(Vec3(0.3, -1.0, 0.4)));
    auto rotate = [&](const Json& v) {
        const Vec3 r = transform_vector(rot, Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>()));
        return Json{r.x, r.y, r.z};
    };
    Json turned = base;
    turned["camera"]["eye"] = rotate(base["camera"]["eye"]);
    turned["camera"]["up"] = rotate(Json{0, 1, 0});
    turned["lights"][0]["to_light"] = rotate(base["lights"][0]["to_light"]);
    const Film a = render_film(prepare_scene(base.dump())), b = render_film(prepare_scene(turned.dump()));
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.mean(x, y)[c], b.mean(x, y)[c], 1e-6 + 1e-4 * a.mean(x, y)[c]);
}

namespace {

// A wide slab of depth D (z from -D to 0) and one camera ray straight down through its middle.
Json slab_scene(double D, double sigma_a, double sigma_s, const Json& phase, const Json& lights,
                const Json& integrator) {
    Json medium = {{"name", "m"}, {"type", "homogeneous"}, {"sigma_a", sigma_a}, {"sigma_s", sigma_s}};
    medium.update(phase);
    return {{"version", 1},
            {"camera", {{"type", "orthographic"}, {"eye", {0, 0, 5}}, {"look_at", {0, 0, 0}}, {"view_height", 1}}},
            {"film", {{"width", 1}, {"height", 1}, {"spp", 1}, {"output", "u.exr"}}},
            {"media", {medium}},
            {"shapes", {{{"type", "box"}, {"min", {-1e3, -1e3, -D}}, {"max", {1e3, 1e3, 0}}, {"interior", "m"}}}},
            {"lights", lights},
            {"integrator", integrator}};
}

RGB radiance_down(const Json& scene) {
    const PreparedScene r = prepare_scene(scene.dump());
    SampleStream stream(0, 0, 0);
    Scratch scratch;
    return r->integrator().radiance(Ray{Vec3(0, 0, 5), Vec3(0, 0, -1)}, stream, scratch);
}

const Json k_iso = {{"phase", "isotropic"}};

}  // namespace

// docs/physics.md 6.1, with a uniform sky: under forward-only transport the slab passes L0 e^{-aD}
// exactly. pi-wkb's sky term (straight paths along d_v, exiting at the back face with
// l_b = bD) is L0 e^{-aD}(1 - e^{-bD}); with the unscattered L0 e^{-cD} the sum is exact, for
// any n_w (W_i = 1/n_w) and any phase function (P_MS is normalised).
TEST(PiWkb, ForwardOnlySlabUnderASkyIsExactAndInvariantUnderNw) {
    const double D = 1.5, a = 0.3, b = 1.7, L0 = 0.8;
    for (const Json& phase :
         {k_iso, Json{{"phase", "henyey_greenstein"}, {"g", 0.999}}, Json{{"phase", "gaussian"}, {"mu", 0.11}}})
        for (int n_w : {1, 3, 7}) {
            const Json lights = {{{"type", "environment"}, {"radiance", L0}}};
            const RGB L = radiance_down(slab_scene(D, a, b, phase, lights, {{"type", "pi-wkb"}, {"n_w", n_w}}));
            EXPECT_NEAR(L.g, L0 * std::exp(-a * D), 1e-6 * L0) << phase.dump() << " n_w " << n_w;
        }
}

// docs/physics.md 6.1 with a delta light along the view: the quasi-MPPs are straight, so
// L_msc = b E T_L w C integrated along the ray is, for an isotropic phase function
// (C = 1/(4 pi)), E/(4 pi) e^{-cD} (e^{bD} - 1 - bD): orders >= 2 of the forward sum, the
// same for every n_w.
TEST(PiWkb, ForwardOnlySlabUnderTheSunMatchesTheClosedFormForEveryNw) {
    const double D = 1.5, a = 0.3, b = 1.7, c = a + b, E = 2.0;
    const double expected = E * k_inv_4pi * std::exp(-c * D) * (std::exp(b * D) - 1.0 - b * D);
    const Json lights = {{{"type", "directional"}, {"to_light", {0, 0, -1}}, {"irradiance", E}}};
    const RGB direct = radiance_down(slab_scene(D, a, b, k_iso, lights, {{"type", "direct"}}));
    for (int n_w : {1, 3, 7}) {
        const Json pi = {{"type", "pi-wkb"}, {"n_w", n_w}, {"dl", 1e-4}, {"dl_growth", 0.0}};
        const RGB L_msc = radiance_down(slab_scene(D, a, b, k_iso, lights, pi)) - direct;
        EXPECT_NEAR(L_msc.g, expected, 1e-6 * expected) << "n_w " << n_w;
    }
}

// docs/physics.md 6.2: light perpendicular to the view (a ball of radius 0.5 seen through its
// centre, lit from the side); as g -> 1 nothing is scattered into the view, so L_msc -> 0
// (this fails if the angle of C were measured to the path's tangent).
TEST(PiWkb, PerpendicularLightGivesNoMultipleScatteringAsGTendsToOne) {
    const Json lights = {{{"type", "directional"}, {"to_light", {1, 0, 0}}, {"irradiance", 1.0}}};
    double previous = k_infinity, isotropic = 0.0;
    for (double g : {0.0, 0.9, 0.99, 0.999}) {
        const Json phase = {{"phase", "henyey_greenstein"}, {"g", g}};
        auto ball = [&](const std::string& integrator) {
            Json j = slab_scene(1.0, 0.05, 1.0, phase, lights, {{"type", integrator}});
            j["shapes"][0] = {{"type", "sphere"}, {"center", {0, 0, -0.5}}, {"radius", 0.5}, {"interior", "m"}};
            return radiance_down(j);
        };
        const double L_msc = (ball("pi-wkb") - ball("direct")).g;
        EXPECT_GE(L_msc, 0.0);
        EXPECT_LT(L_msc, previous) << g;
        previous = L_msc;
        if (g == 0.0) isotropic = L_msc;
    }
    EXPECT_GT(isotropic, 0.0);
    EXPECT_LT(previous, 1e-2 * isotropic);
}

// A camera ray that grazes a ball's limb on the side away from the light crosses a chord of
// scattering depth l_v = 0.02, while its quasi-MPP turns into the ball towards the lit side and
// gathers l >> l_v there. Light reaches the camera only if it scatters on that chord (until its
// first scattering the reversed photon runs straight along d_v), so L_msc is at most of order
// l_v times the light scattered inside; with w taking l from the path alone the limb was as
// bright as the ball's centre (the bright rim along the bottom of cloud_vdb).
TEST(PiWkb, GrazingViewRayScattersNoMoreThanItsChordAllows) {
    const Json lights = {{{"type", "directional"}, {"to_light", {1, 0, 0}}, {"irradiance", 1.0}}};
    const Json phase = {{"phase", "henyey_greenstein"}, {"g", 0.5}};
    const double sigma_s = 5.0, chord = 0.004;  // l_v = 0.02
    const double r = std::sqrt(1.0 - 0.25 * chord * chord);
    auto ball = [&](const std::string& integrator, double x) {
        Json j = slab_scene(1.0, 0.05, sigma_s, phase, lights, {{"type", integrator}});
        j["shapes"][0] = {{"type", "sphere"}, {"center", {0, 0, -2}}, {"radius", 1}, {"interior", "m"}};
        const PreparedScene p = prepare_scene(j.dump());
        SampleStream stream(0, 0, 0);
        Scratch scratch;
        return p->integrator().radiance(Ray{Vec3(x, 0, 5), Vec3(0, 0, -1)}, stream, scratch).g;
    };
    const double centre = ball("pi-wkb", 0.0) - ball("direct", 0.0);
    const double limb = ball("pi-wkb", -r) - ball("direct", -r);
    ASSERT_GT(centre, 0.0);
    EXPECT_GE(limb, 0.0);
    EXPECT_LT(limb, 0.1 * centre) << "limb " << limb << ", centre " << centre;
}

// exp(-action) weights: identical straight paths (light along the view) have equal actions
// up to absorption, so the forward-only closed form holds with them too.
TEST(PiWkb, ActionWeightsSumToOne) {
    const double D = 1.5, a = 0.3, b = 1.7, L0 = 0.8;
    const Json lights = {{{"type", "environment"}, {"radiance", L0}}};
    const RGB L =
        radiance_down(slab_scene(D, a, b, k_iso, lights, {{"type", "pi-wkb"}, {"n_w", 5}, {"weights", "action"}}));
    EXPECT_NEAR(L.g, L0 * std::exp(-a * D), 1e-6 * L0);
}

// Reading B (docs/physics.md 1.4): the end point of a quasi-MPP of total scattering depth l in a
// homogeneous medium lies on the bisector of d_v and w_L, at 2 S sin(theta/2) / theta from
// the start (S = l / b): each sample of reading B is such an end point.
TEST(Mpp, EndPointsOfReadingBLieOnTheBisector) {
    const Scene s = wide_medium(2.0);
    const SceneAccel accel(s);
    const Vec3 from(0, 0, -1), to = glm::normalize(Vec3(1, 0.3, 0.2));
    const MppDirection dir(from, to);
    const Vec3 bisector = glm::normalize(from + to);
    MppMarchParams params;
    params.dl = 0.005;
    params.max_step = 0.5;
    params.stop_at_total = true;
    Scratch scratch;
    for (double total_depth : {0.3, 1.0, 4.0}) {
        const MppExit end = march_mpp(s, accel, 0, Vec3(0), dir, total_depth, 2.0, params, scratch,
                                      [](const MppStep&) { return true; });
        ASSERT_TRUE(end.reached_total);
        EXPECT_NEAR(end.depth, total_depth, 1e-6 * total_depth);
        const double theta = dir.angle(), chord = 2.0 * total_depth * std::sin(theta / 2.0) / theta;
        EXPECT_NEAR(glm::length(end.x - chord * bisector), 0.0, 1e-3 * chord) << total_depth;
    }
}

// With a point light the end direction is the one seen from each step: once the turn is
// complete the path runs straight at the light.
TEST(Mpp, PathsTurnTowardsAPointLightSeenFromWhereTheyAre) {
    const Scene s = wide_medium(1.0);
    const SceneAccel accel(s);
    const PointLight lamp(Vec3(3, 4, 0), RGB(1.0));
    const Vec3 d_v(0, 0, -1);
    const auto towards_lamp = [&](const Vec3& x, double t) {
        return MppDirection(d_v, lamp.arrival(x).to_light).at(t);
    };
    MppMarchParams params;
    params.dl = 0.01;
    params.max_step = 0.05;
    std::vector<Vec3> after_turn;
    Scratch scratch;
    march_mpp(s, accel, 0, Vec3(0), towards_lamp, 0.5, 1.0, params, scratch, [&](const MppStep& st) {
        if (st.depth > 0.6) after_turn.push_back(st.x);
        return glm::length(st.x - Vec3(3, 4, 0)) > 0.5;
    });
    ASSERT_GT(after_turn.size(), 20u);
    const Vec3 start = after_turn.front(), aim = glm::normalize(Vec3(3, 4, 0) - start);
    for (const Vec3& p : after_turn) EXPECT_NEAR(glm::length(glm::cross(p - start, aim)), 0.0, 1e-6);
}

// Reading B under forward-only transport: every path is straight along d_v, so the end points
// are the points of the view ray and the closed forms of docs/physics.md 6.1 hold again.
TEST(PiWkb, ReadingBIsExactInTheForwardOnlySlab) {
    const double D = 1.5, a = 0.3, b = 1.7, c = a + b, E = 2.0, L0 = 0.8;
    const Json sun = {{{"type", "directional"}, {"to_light", {0, 0, -1}}, {"irradiance", E}}};
    const Json pi_b = {{"type", "pi-wkb"}, {"path", "B"}, {"dl", 2e-3}, {"dl_growth", 0.0}};
    const RGB direct = radiance_down(slab_scene(D, a, b, k_iso, sun, {{"type", "direct"}}));
    const double expected = E * k_inv_4pi * std::exp(-c * D) * (std::exp(b * D) - 1.0 - b * D);
    EXPECT_NEAR((radiance_down(slab_scene(D, a, b, k_iso, sun, pi_b)) - direct).g, expected, 1e-5 * expected);
    const Json sky = {{{"type", "environment"}, {"radiance", L0}}};
    EXPECT_NEAR(radiance_down(slab_scene(D, a, b, k_iso, sky, pi_b)).g, L0 * std::exp(-a * D), 1e-6 * L0);
}

// Reading B is a different approximation, not a broken one: in a lit ball it gives finite,
// positive multiple scattering of the same order as reading A.
TEST(PiWkb, ReadingBIsFiniteAndOfTheOrderOfReadingA) {
    Json j = pi_scene(0.95, 3.0, 1.0);
    j["film"]["width"] = j["film"]["height"] = 3;
    j["lights"].erase(1);
    const Film a = render_film(prepare_scene(j.dump()));
    j["integrator"]["path"] = "B";
    const Film b = render_film(prepare_scene(j.dump()));
    for (float v : b.mean_rgb()) ASSERT_TRUE(std::isfinite(v));
    const double ratio = image_mean(b, 1).mean / image_mean(a, 1).mean;
    EXPECT_GT(ratio, 0.3);
    EXPECT_LT(ratio, 3.0);
}

// The probe rule: with only the light direction probed, the n_w paths share one l_tot, so
// with uniform weights n_w = 3 gives n_w = 1's image; a misspelt family is an error naming the field.
TEST(PiWkb, ProbeFamiliesChooseTheTotalDepths) {
    Json j = pi_scene(0.95, 3.0, 1.0);
    j["film"]["width"] = j["film"]["height"] = 4;
    j["integrator"] = {{"type", "pi-wkb"}, {"probes", "light"}, {"weights", "uniform"}, {"n_w", 3}};
    const Film three = render_film(prepare_scene(j.dump()));
    j["integrator"]["n_w"] = 1;
    const Film one = render_film(prepare_scene(j.dump()));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(image_mean(three, c).mean, image_mean(one, c).mean, 1e-12);
    j["integrator"]["probes"] = "axes,diagnals";
    try {
        prepare_scene(j.dump());
        FAIL() << "accepted a misspelt probe family";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/integrator/probes"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("diagnals"), std::string::npos) << e.what();
    }
}

// epsilon ends a path once w has fallen below it: never brighter, and 0 keeps every step.
TEST(PiWkb, EarlyTerminationOnlyDropsLight) {
    Json j = pi_scene(0.3, 20.0, 1.0);  // strongly absorbing: w dies out along long paths
    j["film"]["width"] = j["film"]["height"] = 4;
    j["integrator"]["epsilon"] = 0.0;
    const double all = image_mean(render_film(prepare_scene(j.dump())), 1).mean;
    j["integrator"]["epsilon"] = 1e-2;
    const double cut = image_mean(render_film(prepare_scene(j.dump())), 1).mean;
    EXPECT_LT(cut, all);
    EXPECT_GT(cut, 0.0);
    j["integrator"].erase("epsilon");  // the default, 1e-12, cuts nothing visible
    EXPECT_NEAR(image_mean(render_film(prepare_scene(j.dump())), 1).mean, all, 1e-9 * all);
}

// A dense ball lit from the camera's side: the light reaches only a skin one mean free path
// (0.02) deep, thinner than the longest step (0.054). Integrating T_L over each step as an
// exponential makes reading A's answer independent of the step size; sampling T_L at the
// step's midpoint alone aliased the skin (a speckled image, far too dark on milk: BENCHMARKS.md,
// "pi-wkb against volpath").
TEST(PiWkb, ThinLitSkinIsIntegratedIndependentlyOfTheStepSize) {
    const Json lights = {{{"type", "directional"}, {"to_light", {-1, 1, 1}}, {"irradiance", 1.0}}};
    const Json phase = {{"phase", "henyey_greenstein"}, {"g", 0.9}};
    auto ball = [&](const Json& integrator) {
        Json j = slab_scene(1.0, 0.01, 50.0, phase, lights, integrator);
        j["shapes"][0] = {{"type", "sphere"}, {"center", {0.3, 0, -1}}, {"radius", 1}, {"interior", "m"}};
        return radiance_down(j);
    };
    const RGB direct = ball({{"type", "direct"}});
    const double fine = (ball({{"type", "pi-wkb"}, {"dl", 0.02}, {"dl_growth", 0.0}}) - direct).g;
    const double coarse = (ball({{"type", "pi-wkb"}, {"dl", 0.5}, {"dl_growth", 0.2}}) - direct).g;
    ASSERT_GT(fine, 0.0);
    EXPECT_NEAR(coarse, fine, 0.03 * fine);
}

// C is the convolution of two normalised lobes, so it integrates to 1 over the sphere at
// every depth: for HG (both P_MS modes, including eq. 12's lobe beyond the exact mixture's
// isotropic limit) and for the paper's Gaussian (mu = 0.11, g = 0.988); and the paper's
// direction set agrees with the dense quadrature for the Gaussian too.
TEST(PiWkb, AngularTableIntegratesToOneForEveryPhaseFunctionAndMode) {
    const PhaseFunction gaussian(GaussianPhase(0.11)), hg(HenyeyGreensteinPhase{0.9});
    const MsAngularTable tables[] = {
        {hg, MsPhaseMode::exact}, {hg, MsPhaseMode::paper}, {gaussian, MsPhaseMode::exact}};
    for (const MsAngularTable& table : tables)
        for (double ell : {1e-3, 0.5, 5.0, 60.0, 1000.0}) {
            // 2 pi int C d(cos gamma), midpoint rule on gamma = pi x^2 (the table's own spacing).
            double integral = 0.0;
            const int n = 20000;
            for (int i = 0; i < n; ++i) {
                const double x = (i + 0.5) / n, gamma = k_pi * x * x;
                integral += 2.0 * k_pi * table.eval(std::cos(gamma), ell) * std::sin(gamma) * 2.0 * k_pi * x / n;
            }
            EXPECT_NEAR(integral, 1.0, 0.01) << "l " << ell << " table " << (&table - tables);
        }
    const MsAngularTable sampled(gaussian, MsPhaseMode::exact, MsAngularMode::sampled);
    for (double ell : {1e-3, 2.0, 300.0})
        for (double c : {-0.5, 0.9, 0.99, 1.0})
            EXPECT_NEAR(sampled.eval(c, ell), tables[2].eval(c, ell), 0.03 * tables[2].eval(1.0, ell))
                << ell << " " << c;
}

// A point light far away is a directional light: the paths that turn towards it as seen from
// each step, and C and E taken from each step, give the directional image to the light's
// variation across the ball (1e-4).
TEST(PiWkb, AFarPointLightRendersAsTheDirectionalLight) {
    Json j = pi_scene(0.95, 3.0, 1.0);
    j["film"]["width"] = j["film"]["height"] = 4;
    j["lights"].erase(1);
    const Film directional = render_film(prepare_scene(j.dump()));
    const double D = 1e4;
    const Vec3 at = D * glm::normalize(Vec3(-1, 1, 1));
    j["lights"][0] = {{"type", "point"}, {"position", {at.x, at.y, at.z}}, {"intensity", 3.14 * D * D}};
    const Film point = render_film(prepare_scene(j.dump()));
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(image_mean(point, c).mean, image_mean(directional, c).mean, 1e-3 * image_mean(directional, c).mean);
}

// The skin torus (a closed, non-convex mesh, point light) has no black speckles: every pixel
// whose own and neighbours' camera rays enter the skin is lit like its neighbours. A view ray
// that entered a mesh a few float ulps deep had its march start "outside" (Embree hit the entry
// triangle again), so its multiple scattering was lost and some of the torus's pixels were black
// (BENCHMARKS.md, "Translucent objects: `skin_torus` (issue 11, first measurement)").
TEST(PiWkb, NoBlackSpecklesOnAMesh) {
    const int W = 64, H = 48;
    auto session = std::make_unique<RenderSession>(
        load_scene(std::string(PIVOL_SOURCE_DIR) + "/scenes/skin_torus.json",
                   {"/film/width=" + std::to_string(W), "/film/height=" + std::to_string(H), "/film/spp=1"}, "pi-wkb"));
    session->prepare();
    const Film film = render_film(session);
    const Camera camera(session->scene().camera, W, H);
    std::vector<bool> inside(size_t(W) * H);
    RayPath path;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            session->accel().trace(camera.generate_ray((x + 0.5) / W, (y + 0.5) / H), k_infinity, path);
            inside[size_t(y) * W + x] = !path.segments.empty();
        }
    const auto luminance = [&](int x, int y) { return film.mean(x, y).luminance(); };
    int interior = 0, speckles = 0;
    for (int y = 1; y + 1 < H; ++y)
        for (int x = 1; x + 1 < W; ++x) {
            std::vector<double> neighbours;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (inside[size_t(y + dy) * W + x + dx] && (dx || dy))
                        neighbours.push_back(luminance(x + dx, y + dy));
            if (!inside[size_t(y) * W + x] || neighbours.size() < 8) continue;
            ++interior;
            std::nth_element(neighbours.begin(), neighbours.begin() + 4, neighbours.end());
            if (luminance(x, y) < 1e-3 * neighbours[4]) ++speckles;
        }
    EXPECT_GT(interior, 500);
    EXPECT_EQ(speckles, 0) << "of " << interior << " interior pixels";
}
