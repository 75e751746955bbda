// The Fresnel equations against known values (normal incidence, Brewster's angle, grazing
// incidence, total internal reflection, reciprocity under Snell's law) and the interface
// sampling routine (mirror and Snell directions, the Fresnel probability, total internal
// reflection with probability 1).
#include "core/scene/dielectric.h"

#include <gtest/gtest.h>

using namespace pivol;

namespace {

// A direction travelling down onto the plane z = 0 at angle theta from the normal (0, 0, 1).
Vec3 incoming(double theta) { return {std::sin(theta), 0.0, -std::cos(theta)}; }

}  // namespace

TEST(Fresnel, NormalIncidenceGivesTheSquaredIndexContrast) {
    for (double n : {1.33, 1.5, 2.4}) {
        const double R = (n - 1) * (n - 1) / ((n + 1) * (n + 1));
        EXPECT_NEAR(fresnel_dielectric(1.0, n), R, 1e-15) << n;
        EXPECT_NEAR(fresnel_dielectric(-1.0, n), R, 1e-15) << n;  // from inside: the same
        EXPECT_NEAR(fresnel_polarised(1.0, n).s, fresnel_polarised(1.0, n).p, 1e-15);
    }
}

TEST(Fresnel, ParallelPartVanishesAtBrewstersAngle) {
    const double n = 1.5, theta_b = std::atan(n);
    EXPECT_NEAR(fresnel_polarised(std::cos(theta_b), n).p, 0.0, 1e-15);
    EXPECT_GT(fresnel_polarised(std::cos(theta_b), n).s, 0.1);  // Born & Wolf fig. 1.12: R_s = 0.148
    EXPECT_GT(fresnel_polarised(std::cos(theta_b + 0.05), n).p, 1e-4);
}

TEST(Fresnel, GrazingIncidenceReflectsEverything) {
    EXPECT_NEAR(fresnel_dielectric(0.0, 1.5), 1.0, 1e-12);
    EXPECT_GT(fresnel_dielectric(1e-4, 1.5), 0.999);
}

TEST(Fresnel, IndexOneIsNoInterface) {
    for (double c : {1.0, 0.7, 0.1, -0.5}) EXPECT_NEAR(fresnel_dielectric(c, 1.0), 0.0, 1e-15) << c;
}

TEST(Fresnel, SameFromBothSidesOfSnellsLaw) {
    const double n = 1.35;
    for (double theta_i = 0.0; theta_i < 1.55; theta_i += 0.1) {
        const double theta_t = std::asin(std::sin(theta_i) / n);
        // The same pair of rays traversed backwards: from inside at theta_t.
        EXPECT_NEAR(fresnel_dielectric(std::cos(theta_i), n), fresnel_dielectric(std::cos(theta_t), 1.0 / n), 1e-12)
            << theta_i;
        EXPECT_NEAR(fresnel_dielectric(std::cos(theta_i), n), fresnel_dielectric(-std::cos(theta_t), n), 1e-12);
    }
}

TEST(Fresnel, TotalInternalReflectionBeyondTheCriticalAngle) {
    const double n = 1.35, critical = std::asin(1.0 / n);
    EXPECT_EQ(fresnel_dielectric(std::cos(critical + 1e-3), 1.0 / n), 1.0);
    EXPECT_EQ(fresnel_dielectric(std::cos(1.2), 1.0 / n), 1.0);
    EXPECT_LT(fresnel_dielectric(std::cos(critical - 1e-3), 1.0 / n), 1.0);
}

TEST(DielectricSampling, TotalInternalReflectionReflectsWithProbabilityOne) {
    const double n = 1.35, theta = std::asin(1.0 / n) + 0.05;
    const Vec3 d = incoming(theta), normal(0, 0, 1);
    for (double u : {0.0, 0.5, 0.999999}) {
        const DielectricSample s = sample_dielectric(d, normal, 1.0 / n, u);
        EXPECT_FALSE(s.refracted) << u;
        EXPECT_NEAR(glm::length(s.dir - Vec3(d.x, d.y, -d.z)), 0.0, 1e-12);
    }
}

TEST(DielectricSampling, ChoosesByTheFresnelProbability) {
    const double n = 1.5, theta = 0.6;
    const Vec3 d = incoming(theta), normal(0, 0, 1);
    const double F = fresnel_dielectric(std::cos(theta), n);
    EXPECT_FALSE(sample_dielectric(d, normal, n, F * 0.999).refracted);
    const DielectricSample t = sample_dielectric(d, normal, n, F * 1.001);
    ASSERT_TRUE(t.refracted);
    EXPECT_NEAR(glm::length(t.dir), 1.0, 1e-12);
    EXPECT_LT(t.dir.z, 0.0);                           // went through
    EXPECT_NEAR(t.dir.x, std::sin(theta) / n, 1e-12);  // Snell: sin_t = sin_i / n, in the plane of incidence
    EXPECT_NEAR(t.dir.y, 0.0, 1e-15);
}

TEST(DielectricSampling, NormalIncidenceGoesStraightThroughAndIndexOneDoesNotBend) {
    const Vec3 normal(0, 0, 1);
    EXPECT_NEAR(glm::length(sample_dielectric(incoming(0.0), normal, 1.5, 0.9).dir - incoming(0.0)), 0.0, 1e-15);
    const DielectricSample s = sample_dielectric(incoming(0.8), normal, 1.0, 0.0);
    EXPECT_TRUE(s.refracted);
    EXPECT_NEAR(glm::length(s.dir - incoming(0.8)), 0.0, 1e-12);
}
