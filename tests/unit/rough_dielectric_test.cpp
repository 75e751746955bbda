// The GGX rough dielectric (core/scene/rough_dielectric.h) against what it must satisfy: the
// distribution of normals projects to unit area, visible normals and BSDF directions are
// sampled with the densities claimed (chi-square), the BSDF is reciprocal in the form radiance
// transport requires, it conserves energy within the single-scattering model's loss, and it
// tends to the smooth interface's Fresnel split as the roughness vanishes.
#include "core/scene/rough_dielectric.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/rng.h"
#include "core/scene/dielectric.h"
#include "tests/unit/chi2.h"

using namespace pivol;

namespace {

constexpr double k_eta = 1.5;

Vec3 direction(double theta, double phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// The integral of f over the sphere, by the midpoint rule in (theta, phi).
template <typename F>
double sphere_integral(F f, int n_theta = 1600, int n_phi = 400) {
    double sum = 0.0;
    for (int i = 0; i < n_theta; ++i) {
        const double theta = k_pi * (i + 0.5) / n_theta;
        for (int j = 0; j < n_phi; ++j) sum += f(direction(theta, 2.0 * k_pi * (j + 0.5) / n_phi)) * std::sin(theta);
    }
    return sum * (k_pi / n_theta) * (2.0 * k_pi / n_phi);
}

// The hemispherical albedo of wo, the integral of f |cos theta_i| over all wi, estimated from the
// sampler, with the transmitted part's radiance factor eta'^2 taken out (energy, not radiance).
double albedo(const RoughDielectric& bsdf, const Vec3& wo, int n, uint64_t seed) {
    SampleStream stream(seed);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        const RoughDielectric::Sample s = bsdf.sample(wo, stream.next(), stream.next2());
        const double eta_prime = wo.z > 0.0 ? k_eta : 1.0 / k_eta;
        sum += s.value * (s.refracted ? eta_prime * eta_prime : 1.0);
    }
    return sum / n;
}

}  // namespace

TEST(RoughDielectric, NormalsProjectToUnitArea) {
    for (const double alpha : {0.05, 0.3, 1.0}) {
        const RoughDielectric bsdf(alpha, k_eta);
        EXPECT_NEAR(sphere_integral([&](const Vec3& m) { return bsdf.distribution(m) * m.z; }, 6000, 64), 1.0, 2e-3)
            << alpha;
        // And the visible normals of any direction are a density (Heitz 2014, eq. 17).
        const Vec3 w = direction(1.2, 0.3);
        EXPECT_NEAR(
            sphere_integral([&](const Vec3& m) { return bsdf.visible_normal_pdf(w, m) * (m.z > 0.0); }, 6000, 256), 1.0,
            3e-3)
            << alpha;
    }
}

TEST(RoughDielectric, ChiSquareOfTheVisibleNormalsAndTheDirections) {
    int k = 0;
    const int tests = 3 * 2 * 2;
    for (const double alpha : {0.25, 0.6, 1.0})
        for (const double theta_o : {0.4, 1.3})
            for (const bool inside : {false, true}) {
                const RoughDielectric bsdf(alpha, k_eta);
                const Vec3 wo = direction(inside ? k_pi - theta_o : theta_o, 0.7);
                SampleStream stream(500 + k++);
                const Vec3 w_visible = inside ? -wo : wo;
                const test::Chi2Result normals = test::chi2_direction_test(
                    [&](int) { return bsdf.sample_visible_normal(w_visible, stream.next2()); },
                    [&](const Vec3& m) { return m.z > 0.0 ? bsdf.visible_normal_pdf(w_visible, m) : 0.0; },
                    Vec3(0.0, 0.0, 1.0), 200000, 40, 8, 32);
                EXPECT_GT(normals.p_value, 1e-3 / tests) << alpha << " " << theta_o << " " << inside << "\n"
                                                         << normals.table;
                // Directions that fall on the wrong side are no sample: the density of those
                // that are is pdf over its integral.
                const double mass = sphere_integral([&](const Vec3& wi) { return bsdf.pdf(wo, wi); });
                const test::Chi2Result directions = test::chi2_direction_test(
                    [&](int) {
                        for (;;) {
                            const RoughDielectric::Sample s = bsdf.sample(wo, stream.next(), stream.next2());
                            if (s.value > 0.0) return s.wi;
                        }
                    },
                    [&](const Vec3& wi) { return bsdf.pdf(wo, wi) / mass; }, Vec3(0.0, 0.0, 1.0), 200000, 40, 8, 32);
                EXPECT_GT(directions.p_value, 1e-3 / tests) << alpha << " " << theta_o << " " << inside << "\n"
                                                            << directions.table;
                EXPECT_GT(mass, 0.5);
                EXPECT_LE(mass, 1.0 + 1e-3);
            }
}

TEST(RoughDielectric, ChiSquareDetectsAWrongDensity) {
    const RoughDielectric sampled(0.5, k_eta), judged(0.6, k_eta);
    const Vec3 wo = direction(0.6, 0.0);
    SampleStream stream(9);
    const test::Chi2Result r = test::chi2_direction_test(
        [&](int) { return sampled.sample_visible_normal(wo, stream.next2()); },
        [&](const Vec3& m) { return m.z > 0.0 ? judged.visible_normal_pdf(wo, m) : 0.0; }, Vec3(0.0, 0.0, 1.0), 200000);
    EXPECT_LT(r.p_value, 1e-6);
}

// Radiance's BSDF is reciprocal up to the indices (Veach 1997, sec. 5.2): f(wo, wi) / eta_o^2 =
// f(wi, wo) / eta_i^2, eta_o and eta_i the indices on wo's and wi's sides.
TEST(RoughDielectric, ReciprocityWithTheIndices) {
    const RoughDielectric bsdf(0.4, k_eta);
    SampleStream stream(3);
    for (int i = 0; i < 200; ++i) {
        const Vec3 wo = direction(std::acos(2.0 * stream.next() - 1.0), 2.0 * k_pi * stream.next());
        const Vec3 wi = direction(std::acos(2.0 * stream.next() - 1.0), 2.0 * k_pi * stream.next());
        const double n_o = wo.z > 0.0 ? 1.0 : k_eta, n_i = wi.z > 0.0 ? 1.0 : k_eta;
        const double forward = bsdf.eval(wo, wi) / (n_o * n_o), backward = bsdf.eval(wi, wo) / (n_i * n_i);
        EXPECT_NEAR(forward, backward, 1e-9 * std::max(1.0, forward)) << i;
    }
}

// Energy: at most 1, near-smooth surfaces lose nothing, and the single-scattering model's loss
// (the light that would scatter between microfacets again, Heitz et al. 2016) grows with the
// roughness, more from inside, where more facets reflect totally (docs/physics.md 11.1 has the
// table: at alpha 1 and normal incidence 11 % from outside, 58 % from inside).
TEST(RoughDielectric, ConservesEnergyUpToTheSingleScatteringLoss) {
    for (const bool inside : {false, true}) {
        const Vec3 wo = direction(inside ? k_pi - 0.5 : 0.5, 0.2);
        double previous = albedo(RoughDielectric(0.02, k_eta), wo, 200000, 1);
        EXPECT_NEAR(previous, 1.0, 5e-3) << inside;
        for (const double alpha : {0.3, 0.6, 1.0}) {
            const double rho = albedo(RoughDielectric(alpha, k_eta), wo, 200000, 2);
            EXPECT_LT(rho, previous) << inside << " " << alpha;
            previous = rho;
        }
        EXPECT_GT(previous, inside ? 0.35 : 0.8) << inside;
    }
}

// As alpha goes to 0 the reflected share tends to the smooth interface's Fresnel reflectance.
TEST(RoughDielectric, TendsToTheSmoothInterface) {
    for (const double theta_o : {0.2, 0.9, 1.3}) {
        const Vec3 wo = direction(theta_o, 0.0);
        const RoughDielectric bsdf(0.01, k_eta);
        SampleStream stream(11);
        double reflected = 0.0;
        const int n = 100000;
        for (int i = 0; i < n; ++i) {
            const RoughDielectric::Sample s = bsdf.sample(wo, stream.next(), stream.next2());
            if (!s.refracted) reflected += s.value;
        }
        EXPECT_NEAR(reflected / n, fresnel_dielectric(std::cos(theta_o), k_eta), 5e-3) << theta_o;
    }
}
