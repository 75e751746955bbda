// Phase functions: normalisation, mean cosine, orientation, sampled value = pdf, and a
// chi-square test of every sampler against its pdf.
#include "core/media/phase.h"

#include <gtest/gtest.h>

#include "core/base/rng.h"
#include "core/base/sampling.h"
#include "tests/unit/chi2.h"

using namespace pivol;

namespace {

std::vector<PhaseFunction> phase_functions() {
    return {PhaseFunction(IsotropicPhase{}),
            PhaseFunction(HenyeyGreensteinPhase{0.0}),
            PhaseFunction(HenyeyGreensteinPhase{0.5}),
            PhaseFunction(HenyeyGreensteinPhase{0.9}),
            PhaseFunction(HenyeyGreensteinPhase{0.99}),
            PhaseFunction(HenyeyGreensteinPhase{-0.9}),
            PhaseFunction(GaussianPhase(0.11)),
            PhaseFunction(GaussianPhase(0.6)),
            PhaseFunction(GaussianPhase(2.0))};
}

// Integral over the sphere of f(theta) with theta measured from +z, in a grid dense near 0.
double sphere_integral(const std::function<double(const Vec3&)>& f) {
    const int n = 20000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        // theta = pi x^3, dense near theta = 0 where narrow lobes live (midpoint in x)
        const double x = (i + 0.5) / n;
        const double theta = k_pi * x * x * x, dtheta = 3 * k_pi * x * x / n;
        sum += f({std::sin(theta), 0.0, std::cos(theta)}) * std::sin(theta) * dtheta;
    }
    return 2 * k_pi * sum;
}

}  // namespace

TEST(Phase, NormalisedToOne) {
    const Vec3 w_in(0, 0, 1);
    for (const PhaseFunction& p : phase_functions())
        EXPECT_NEAR(sphere_integral([&](const Vec3& d) { return p.eval(w_in, d); }), 1.0, 1e-4) << p.mean_cosine();
}

TEST(Phase, MeanCosineEqualsG) {
    const Vec3 w_in(0, 0, 1);
    for (const PhaseFunction& p : phase_functions()) {
        const double mean = sphere_integral([&](const Vec3& d) { return p.eval(w_in, d) * d.z; });
        EXPECT_NEAR(mean, p.mean_cosine(), 1e-4);
    }
    // The paper's Gaussian with mu = 0.11 read as exp(-theta^2/(2 mu^2)): g = 0.98800 (docs/physics.md 1.5).
    EXPECT_NEAR(GaussianPhase(0.11).mean_cosine(), 0.98800, 5e-5);
}

TEST(Phase, ForwardScatteringForPositiveG) {
    // Convention check: with g > 0, light keeps travelling roughly the way it came.
    const PhaseFunction p(HenyeyGreensteinPhase{0.9});
    const Vec3 w_in(0, 0, 1);
    SampleStream s(5);
    int forward = 0;
    for (int i = 0; i < 10000; ++i) forward += glm::dot(p.sample(w_in, s).dir, w_in) > 0.0;
    EXPECT_GT(forward, 9000);
    EXPECT_GT(p.eval(w_in, w_in), p.eval(w_in, -w_in) * 1000);
}

TEST(Phase, HenyeyGreensteinStableNearGOne) {
    // Straight forward at g = 0.999999: (1+g)/(4 pi (1-g)^2), no cancellation.
    const double g = 0.999999;
    const HenyeyGreensteinPhase hg{g};
    EXPECT_NEAR(hg.eval({0, 0, 1}, {0, 0, 1}) / ((1 + g) / (4 * k_pi * (1 - g) * (1 - g))), 1.0, 1e-6);
    SampleStream s(11);
    for (int i = 0; i < 1000; ++i) {
        const PhaseSample ps = hg.sample({0, 0, 1}, s.next2());
        ASSERT_TRUE(is_finite(ps.dir));
        ASSERT_NEAR(glm::length(ps.dir), 1.0, 1e-12);
        ASSERT_TRUE(std::isfinite(ps.value));
    }
}

TEST(Phase, SampledValueIsThePdf) {
    const Vec3 w_in = glm::normalize(Vec3(0.3, -0.4, 0.8));
    for (const PhaseFunction& p : phase_functions()) {
        SampleStream s(3);
        for (int i = 0; i < 200; ++i) {
            const PhaseSample ps = p.sample(w_in, s);
            ASSERT_NEAR(ps.value / p.eval(w_in, ps.dir), 1.0, 1e-6);
        }
    }
}

TEST(Phase, ChiSquareOfEverySampler) {
    const Vec3 w_in = glm::normalize(Vec3(-0.2, 0.5, 0.7));
    int k = 0;
    for (const PhaseFunction& p : phase_functions()) {
        SampleStream s(1000 + k++);
        const auto r = test::chi2_direction_test([&](int) { return p.sample(w_in, s).dir; },
                                                 [&](const Vec3& d) { return p.eval(w_in, d); }, w_in, 200000);
        // Sidak-style: 9 tests at an overall 1e-3 level.
        EXPECT_GT(r.p_value, 1e-3 / 9) << "g=" << p.mean_cosine() << " dof=" << r.dof << "\n" << r.table;
    }
}

TEST(Phase, ChiSquareDetectsAWrongSampler) {
    // The test has power: HG(0.8) samples judged against the HG(0.9) pdf must fail.
    const Vec3 w_in(0, 0, 1);
    const HenyeyGreensteinPhase wrong{0.8}, right{0.9};
    SampleStream s(77);
    const auto r = test::chi2_direction_test([&](int) { return wrong.sample(w_in, s.next2()).dir; },
                                             [&](const Vec3& d) { return right.eval(w_in, d); }, w_in, 200000);
    EXPECT_LT(r.p_value, 1e-6);
}

TEST(Sampling, CosineHemisphereChiSquare) {
    SampleStream s(8);
    const auto r =
        test::chi2_direction_test([&](int) { return sample_cosine_hemisphere(s.next2()); },
                                  [](const Vec3& d) { return std::max(0.0, d.z) * k_inv_pi; }, Vec3(0, 0, 1), 200000);
    EXPECT_GT(r.p_value, 1e-3) << r.table;
}

TEST(Sampling, UniformSphereChiSquare) {
    SampleStream s(9);
    const auto r = test::chi2_direction_test([&](int) { return sample_uniform_sphere(s.next2()); },
                                             [](const Vec3&) { return k_inv_4pi; }, Vec3(0, 1, 0), 200000);
    EXPECT_GT(r.p_value, 1e-3) << r.table;
}

TEST(Sampling, VonMisesFisherChiSquareAndMeanCosine) {
    SampleStream s(10);
    for (double kappa : {1e-9, 0.5, 82.6, 1e4}) {
        const Vec3 axis = glm::normalize(Vec3(0.3, -0.2, 1.0));
        const auto r = test::chi2_direction_test(
            [&](int) { return sample_von_mises_fisher(axis, kappa, s.next2()); },
            [&](const Vec3& d) { return von_mises_fisher_pdf(glm::dot(d, axis), kappa); }, axis, 200000);
        EXPECT_GT(r.p_value, 1e-3) << "kappa " << kappa << "\n" << r.table;
    }
    for (double m : {1e-4, 0.3, 0.988, 0.9999}) {
        const double k = von_mises_fisher_kappa(m);
        EXPECT_NEAR(k < 1e-3 ? k / 3.0 : 1.0 / std::tanh(k) - 1.0 / k, m, 1e-9) << m;
    }
}

TEST(Sampling, UnitCirclePointIsCosAndSinOfTwoPiU) {
    // Against long-double cos and sin of 2 pi u (std::cos(2 pi u) in double is off by up to 7e-16:
    // its argument rounds first), at the octants' edges and at random u.
    const long double two_pi = 6.283185307179586476925286766559L;
    SampleStream s(5);
    for (int i = 0; i < 200000; ++i) {
        const double u = i <= 8 ? (i < 8 ? i / 8.0 : 1.0 - 0x1.0p-53) : s.next();
        const Vec2 p = unit_circle_point(u);
        EXPECT_NEAR(p.x, double(std::cos(two_pi * u)), 3e-16) << u;
        EXPECT_NEAR(p.y, double(std::sin(two_pi * u)), 3e-16) << u;
    }
}

TEST(Sampling, UnitExponentialMatchesItsCdfAndLog1p) {
    // On the stream's 2^-53 grid 1 - u is exact, so log(1 - u) agrees with log1p(-u) to rounding,
    // down to the smallest step and up to the largest.
    for (const double u : {0.0, 0x1.0p-53, 12345 * 0x1.0p-53, 0x1.0p-30, 0.5, 0.999, 1.0 - 0x1.0p-53}) {
        const double exact = -std::log1p(-u);
        EXPECT_NEAR(sample_unit_exponential(u), exact, 4e-16 * exact) << u;
    }
    const int bins = 40, n = 200000;  // binned chi-square against F(t) = 1 - e^{-t} on [0, 8)
    std::vector<double> observed(bins, 0.0);
    SampleStream s(77);
    for (int i = 0; i < n; ++i) {
        const double t = sample_unit_exponential(s.next());
        ASSERT_GE(t, 0.0);
        if (t < 8.0) observed[int(t / 8.0 * bins)] += 1;
    }
    double chi2 = 0.0;
    for (int b = 0; b < bins; ++b) {
        const double expected = n * (std::exp(-8.0 * b / bins) - std::exp(-8.0 * (b + 1) / bins));
        chi2 += (observed[b] - expected) * (observed[b] - expected) / expected;
    }
    EXPECT_GT(test::gamma_q(0.5 * (bins - 1), 0.5 * chi2), 1e-3);
}

TEST(Sampling, TruncatedExponentialMatchesItsCdf) {
    // Binned chi-square in t against the closed-form cdf F(t) = (1-e^{-sigma t})/(1-e^{-sigma L}),
    // for optical depths from the thin to the stiff extreme.
    for (double tau : {1e-8, 0.3, 5.0, 1e4}) {
        const double sigma = tau, length = 1.0;
        const double t_max = std::min(length, 20.0 / sigma);
        auto cdf = [&](double t) {
            return tau < 1e-6 ? t / length : std::expm1(-sigma * t) / std::expm1(-sigma * length);
        };
        const int bins = 50, n = 100000;
        std::vector<double> obs(bins, 0.0);
        SampleStream s(uint64_t(tau * 1e3) + 1);
        for (int i = 0; i < n; ++i) {
            const double t = sample_truncated_exponential(sigma, length, s.next());
            ASSERT_GE(t, 0.0);
            ASSERT_LE(t, length);
            obs[std::min(bins - 1, int(t / t_max * bins))] += 1;
        }
        double chi2 = 0.0;
        int cells = 0;
        for (int b = 0; b < bins; ++b) {
            const double e = n * (cdf(t_max * (b + 1) / bins) - cdf(t_max * b / bins));
            if (e < 5) continue;
            chi2 += (obs[b] - e) * (obs[b] - e) / e;
            ++cells;
        }
        EXPECT_GT(test::gamma_q(0.5 * (cells - 1), 0.5 * chi2), 1e-3) << "tau=" << tau;
        // The pdf is the derivative of that cdf.
        for (double t : {0.1 * t_max, 0.5 * t_max}) {
            const double h = 1e-6 * t_max;
            EXPECT_NEAR(truncated_exponential_pdf(sigma, length, t), (cdf(t + h) - cdf(t - h)) / (2 * h),
                        1e-5 * truncated_exponential_pdf(sigma, length, t) + 1e-9);
        }
    }
}
