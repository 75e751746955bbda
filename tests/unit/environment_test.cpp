// The environment (core/scene/environment.h) and its 2-D piecewise-constant distribution
// (core/base/piecewise_constant.h): known probabilities, pdf(sample) consistency, the pdf's
// integral, a chi-square test of the sampling, the mean, and the map's axis convention.
#include "core/scene/environment.h"

#include <gtest/gtest.h>

#include "core/base/rng.h"
#include "core/scene/equal_area_sphere.h"
#include "tests/unit/chi2.h"

using namespace pivol;

namespace {

// A smooth sky (bright towards a "sun" direction, a gradient from zenith to nadir) on a w x h
// map, so that the chi-square cells' quadrature sees no large jumps.
EnvironmentMap smooth_sky(int w, int h) {
    EnvironmentMap map{w, h, std::vector<RGB>(size_t(w) * h)};
    const Vec3 sun = glm::normalize(Vec3(0.3, 0.6, -0.5));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double theta = k_pi * (y + 0.5) / h, phi = 2 * k_pi * (x + 0.5) / w;
            const Vec3 d(-std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
            const double glow = std::exp(4.0 * (glm::dot(d, sun) - 1.0));
            map.texels[size_t(y) * w + x] = RGB(0.1 + 2.0 * glow, 0.2 + 1.5 * glow, 0.4 + glow) * (1.2 - 0.5 * d.y);
        }
    return map;
}

// Every texel black but one: all the light in one cell, as a small sun is.
EnvironmentMap one_bright_texel(int w, int h, int x, int y, const RGB& L) {
    EnvironmentMap map{w, h, std::vector<RGB>(size_t(w) * h, RGB(0.0))};
    map.texels[size_t(y) * w + x] = L;
    return map;
}

Mat3 rotation(const Vec3& axis, double degrees) {
    return Mat3(glm::rotate(Mat4(1.0), degrees * k_pi / 180.0, glm::normalize(axis)));
}

// The integral over the sphere of f(dir), midpoint rule on a fine (theta, phi) grid.
template <typename F>
double sphere_integral(const F& f, int n_theta = 1024) {
    double sum = 0.0;
    const int n_phi = 2 * n_theta;
    for (int i = 0; i < n_theta; ++i) {
        const double theta = k_pi * (i + 0.5) / n_theta;
        for (int j = 0; j < n_phi; ++j) {
            const double phi = 2 * k_pi * (j + 0.5) / n_phi;
            sum += f(Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta))) *
                   std::sin(theta);
        }
    }
    return sum * (k_pi / n_theta) * (2 * k_pi / n_phi);
}

}  // namespace

TEST(PiecewiseConstant, ProbabilitiesFollowTheWeightsAndZeroWeightsAreNeverChosen) {
    const PiecewiseConstant1D d({1.0, 0.0, 3.0, 0.0});
    EXPECT_DOUBLE_EQ(d.total(), 4.0);
    EXPECT_DOUBLE_EQ(d.probability(0), 0.25);
    EXPECT_DOUBLE_EQ(d.probability(1), 0.0);
    EXPECT_DOUBLE_EQ(d.probability(2), 0.75);
    for (double u : {0.0, 0.1, 0.2499, 0.25, 0.5, 0.999999}) {
        const auto s = d.sample(u);
        EXPECT_TRUE(s.index == 0 || s.index == 2) << u;
        EXPECT_GE(s.remapped, 0.0);
        EXPECT_LT(s.remapped, 1.0);
        EXPECT_DOUBLE_EQ(s.probability, d.probability(s.index));
    }
    EXPECT_EQ(d.sample(0.25).index, 2);
    EXPECT_NEAR(d.sample(0.625).remapped, 0.5, 1e-12);  // the middle of cell 2's share [0.25, 1)
    const PiecewiseConstant1D zero({0.0, 0.0});         // all zero: uniform, still defined
    EXPECT_DOUBLE_EQ(zero.probability(1), 0.5);
}

TEST(PiecewiseConstant, TwoDimensionalCellProbabilityIsMarginalTimesConditional) {
    // 2 rows x 3 columns: row sums 6 and 4.
    const PiecewiseConstant2D d({1, 2, 3, 4, 0, 0}, 3, 2);
    EXPECT_DOUBLE_EQ(d.probability(2, 0), 0.3);
    EXPECT_DOUBLE_EQ(d.probability(0, 1), 0.4);
    EXPECT_DOUBLE_EQ(d.probability(1, 1), 0.0);
    const auto s = d.sample(Vec2(0.99, 0.7));  // the second row (u.y >= 0.6), its only cell
    EXPECT_EQ(s.row, 1);
    EXPECT_EQ(s.column, 0);
    EXPECT_DOUBLE_EQ(s.probability, 0.4);
    EXPECT_NEAR(s.remapped.y, 0.25, 1e-12);
}

TEST(Environment, UniformSkyIsConstantWithTheUniformSpherePdf) {
    const Environment env(RGB(0.2, 0.3, 0.5));
    EXPECT_TRUE(env.is_constant());
    EXPECT_EQ(env.mean(), RGB(0.2, 0.3, 0.5));
    EXPECT_EQ(env.radiance(Vec3(0, 0, 1)), RGB(0.2, 0.3, 0.5));
    EXPECT_DOUBLE_EQ(env.pdf(Vec3(1, 0, 0)), 1.0 / (4.0 * k_pi));
    const EnvironmentSample s = env.sample(Vec2(0.3, 0.7));
    EXPECT_DOUBLE_EQ(s.pdf, 1.0 / (4.0 * k_pi));
    EXPECT_NEAR(glm::length(s.dir), 1.0, 1e-12);
}

TEST(Environment, SampledDensityAndRadianceAreThoseAtTheSampledDirection) {
    for (const Mat3& r : {Mat3(1.0), rotation(Vec3(1, 2, -0.5), 73.0)}) {
        const Environment env(smooth_sky(48, 24), r);
        SampleStream stream(7);
        int mismatches = 0;
        const int n = 20000;
        for (int i = 0; i < n; ++i) {
            const EnvironmentSample s = env.sample(stream.next2());
            ASSERT_NEAR(glm::length(s.dir), 1.0, 1e-12);
            // Directions on a texel's edge may be looked up in its neighbour: measure zero.
            if (std::abs(s.pdf - env.pdf(s.dir)) > 1e-9 * s.pdf || !(s.radiance == env.radiance(s.dir))) ++mismatches;
        }
        EXPECT_LE(mismatches, n / 1000);
    }
}

TEST(Environment, PdfIntegratesToOneAndMeanIsTheSphereAverage) {
    const Mat3 r = rotation(Vec3(0.2, 1, 0.4), 31.0);
    for (const EnvironmentMap& map : {smooth_sky(32, 16), one_bright_texel(16, 8, 5, 2, RGB(3, 2, 1))}) {
        const Environment env(map, r);
        EXPECT_NEAR(sphere_integral([&](const Vec3& d) { return env.pdf(d); }), 1.0, 2e-3);
        const double mean_g = sphere_integral([&](const Vec3& d) { return env.radiance(d).g; }) / (4 * k_pi);
        EXPECT_NEAR(env.mean().g, mean_g, 2e-3 * mean_g);
        EXPECT_FALSE(env.is_constant());
    }
}

TEST(Environment, OneBrightTexelIsSampledAlwaysAndExactly) {
    // The texel (5, 2) of a 16 x 8 map: theta in [pi/4, 3pi/8], phi in [5pi/8, 3pi/4].
    const Environment env(one_bright_texel(16, 8, 5, 2, RGB(3, 2, 1)), Mat3(1.0));
    const double solid_angle = 2 * k_pi / 16 * (std::cos(k_pi / 4) - std::cos(3 * k_pi / 8));
    SampleStream stream(3);
    for (int i = 0; i < 1000; ++i) {
        const EnvironmentSample s = env.sample(stream.next2());
        EXPECT_EQ(s.radiance, RGB(3, 2, 1));
        EXPECT_NEAR(s.pdf, 1.0 / solid_angle, 1e-9 / solid_angle);
        // Radiance over pdf is the texel's power: zero-variance importance sampling.
        EXPECT_NEAR(s.radiance.r / s.pdf, 3.0 * solid_angle, 1e-12);
    }
    EXPECT_NEAR(env.mean().r, 3.0 * solid_angle / (4 * k_pi), 1e-15);
}

TEST(Environment, SamplingPassesChiSquare) {
    for (const Mat3& r : {Mat3(1.0), rotation(Vec3(-0.3, 0.5, 1), 120.0)}) {
        const Environment env(smooth_sky(64, 32), r);
        SampleStream stream(11);
        const test::Chi2Result chi2 = test::chi2_direction_test([&](int) { return env.sample(stream.next2()).dir; },
                                                                [&](const Vec3& d) { return env.pdf(d); },
                                                                glm::normalize(Vec3(0.3, 0.6, -0.5)), 200000);
        EXPECT_GT(chi2.p_value, 0.001) << chi2.table;
    }
}

TEST(Environment, AxisConvention) {
    // u = phi / 2 pi from the left edge, v = theta / pi from the top, theta from +y, the left
    // edge looking along +z, the centre column along -z, u = 1/4 along -x, u = 3/4 along +x.
    auto texel_seen = [](const Vec3& dir, int w, int h) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if (Environment(one_bright_texel(w, h, x, y, RGB(1.0)), Mat3(1.0)).radiance(dir).r > 0.0)
                    return std::make_pair(x, y);
        return std::make_pair(-1, -1);
    };
    EXPECT_EQ(texel_seen(Vec3(0, 1, 0), 8, 4).second, 0);                     // zenith: top row
    EXPECT_EQ(texel_seen(Vec3(0, -1, 0), 8, 4).second, 3);                    // nadir: bottom row
    EXPECT_EQ(texel_seen(glm::normalize(Vec3(0.01, 0, 1)), 8, 4).first, 7);   // just right of +z: the right edge
    EXPECT_EQ(texel_seen(glm::normalize(Vec3(-0.01, 0, 1)), 8, 4).first, 0);  // just left of +z: the left edge
    EXPECT_EQ(texel_seen(Vec3(-1, 0.1, 0), 8, 4), std::make_pair(2, 1));
    EXPECT_EQ(texel_seen(Vec3(0, 0.1, -1), 8, 4), std::make_pair(4, 1));
    EXPECT_EQ(texel_seen(Vec3(1, -0.1, 0), 8, 4), std::make_pair(6, 2));
    // The rotation turns map space into world space: the map's zenith (its bright top row),
    // turned 90 degrees about +z, looks along -x.
    EnvironmentMap cap = one_bright_texel(8, 4, 0, 0, RGB(1.0));
    std::fill(cap.texels.begin(), cap.texels.begin() + 8, RGB(1.0));
    const Environment turned(cap, rotation(Vec3(0, 0, 1), 90.0));
    EXPECT_GT(turned.radiance(glm::normalize(Vec3(-1, 0.01, 0.01))).r, 0.0);
    EXPECT_EQ(turned.radiance(Vec3(0, 1, 0)).r, 0.0);
}

TEST(EqualAreaMapping, RoundTripsAndCoversTheSphereEvenly) {
    SampleStream stream(5);
    for (int i = 0; i < 10000; ++i) {
        const Vec2 p = stream.next2();
        const Vec3 d = equal_area_square_to_sphere(p);
        ASSERT_NEAR(glm::length(d), 1.0, 1e-12);
        const Vec2 back = equal_area_sphere_to_square(d);
        ASSERT_NEAR(glm::length(back - p), 0.0, 1e-9) << p.x << " " << p.y;
    }
    // The square's centre is +z, its corners -z, the middle of its right edge +x.
    EXPECT_NEAR(equal_area_square_to_sphere({0.5, 0.5}).z, 1.0, 1e-15);
    EXPECT_NEAR(equal_area_square_to_sphere({0.0, 0.0}).z, -1.0, 1e-15);
    EXPECT_NEAR(equal_area_square_to_sphere({1.0, 0.5}).x, 1.0, 1e-15);
}

namespace {
// smooth_sky's radiance laid out on an n x n equal-area square.
EnvironmentMap smooth_equal_area_sky(int n) {
    EnvironmentMap map{n, n, std::vector<RGB>(size_t(n) * n), MapProjection::equal_area};
    const Vec3 sun = glm::normalize(Vec3(0.3, 0.6, -0.5));
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const Vec3 d = equal_area_square_to_sphere({(x + 0.5) / n, (y + 0.5) / n});
            const double glow = std::exp(4.0 * (glm::dot(d, sun) - 1.0));
            map.texels[size_t(y) * n + x] = RGB(0.1 + 2.0 * glow, 0.2 + 1.5 * glow, 0.4 + glow) * (1.2 - 0.5 * d.z);
        }
    return map;
}
}  // namespace

TEST(Environment, EqualAreaMapsSampleTheirOwnPdfAndIntegrateToTheirMean) {
    const Mat3 r = rotation(Vec3(0.2, 1, 0.4), 31.0);
    const Environment env(smooth_equal_area_sky(48), r);
    EXPECT_NEAR(sphere_integral([&](const Vec3& d) { return env.pdf(d); }), 1.0, 2e-3);
    const double mean_g = sphere_integral([&](const Vec3& d) { return env.radiance(d).g; }) / (4 * k_pi);
    EXPECT_NEAR(env.mean().g, mean_g, 2e-3 * mean_g);
    SampleStream stream(13);
    int mismatches = 0;
    for (int i = 0; i < 20000; ++i) {
        const EnvironmentSample s = env.sample(stream.next2());
        if (std::abs(s.pdf - env.pdf(s.dir)) > 1e-9 * s.pdf || !(s.radiance == env.radiance(s.dir))) ++mismatches;
    }
    EXPECT_LE(mismatches, 20);
    const test::Chi2Result chi2 = test::chi2_direction_test([&](int) { return env.sample(stream.next2()).dir; },
                                                            [&](const Vec3& d) { return env.pdf(d); },
                                                            r * glm::normalize(Vec3(0.3, 0.6, -0.5)), 200000);
    EXPECT_GT(chi2.p_value, 0.001) << chi2.table;
}
