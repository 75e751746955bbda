// pi-wkb pieces against PHYSICS.md section 6: MPP geometry (slerp end points, arc of radius
// S/theta in a homogeneous medium, straight through empty space, theta = pi finite and
// deterministic), albedo 0 gives no multiple scattering, stiff optical depth stays finite,
// and the angular table agrees with its closed form.
#include <gtest/gtest.h>

#include "core/ms_phase.h"
#include "integrators/mpp.h"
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

TEST(Mpp, HomogeneousPathIsAnArcOfRadiusSOverTheta) {
    Scene s;
    s.media.push_back(homogeneous_medium("m", RGB(0.0), RGB(2.0)));
    add_bounded_shape(s, sphere_shape(Vec3(0), 100.0), 0);
    const SceneAccel accel(s);
    const Vec3 from(0, 0, -1), to = glm::normalize(Vec3(1, 0, 0.2));
    const MppDirection dir(from, to);
    const double total_depth = 3.0;  // l_tot = 6 at sigma_s = 2; S = 3 units of length
    std::vector<Vec3> points;
    MppMarchParams params;
    params.dl = 0.01;
    params.max_step = 0.5;
    march_mpp(s, accel, 0, Vec3(0), dir, total_depth, 2.0, params, [&](const MppStep& st) {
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
    Scene s = parse_scene(R"({"version":1,"camera":{"eye":[0,0,5],"look_at":[0,0,0]},"film":{"width":2,"height":2,"output":"u.exr"},
      "media":[{"name":"c","type":"noise","resolution":16,"sigma_a":0,"sigma_s":10}]})", "t.json");
    const SceneAccel accel(s);
    const MppDirection dir(Vec3(0, 0, -1), Vec3(1, 0, 0));
    std::vector<MppStep> steps;
    MppMarchParams params;
    params.max_step = 0.01;
    march_mpp(s, accel, 0, Vec3(0.3, 0.2, 0.99), dir, 1.0, 10.0, params, [&](const MppStep& st) {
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
            {"media", {{{"name", "m"}, {"type", "homogeneous"}, {"albedo", albedo}, {"sigma_t", sigma_t},
                        {"phase", "henyey_greenstein"}, {"g", 0.9}}}},
            {"shapes", {{{"type", "sphere"}, {"radius", radius}, {"interior", "m"}}}},
            {"lights", {{{"type", "directional"}, {"to_light", {-1, 1, 1}}, {"irradiance", 3.14}},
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
