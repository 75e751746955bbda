// NFOR (core/denoise/nfor.h): on images whose truth is known, it keeps the mean within the
// noise and lowers the variance, keeps a feature edge sharp, stays finite on black, and gives
// the same result on any number of threads; its least-squares solve is exact where the system
// is and drops what the window cannot determine.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <random>

#include "core/denoise/first_order_regression.h"
#include "core/denoise/nfor.h"

using namespace pivol;

namespace {

constexpr int k_size = 48;

// Two independent half images of `truth` (RGB per pixel) with Gaussian noise of standard
// deviation `sigma`, their variances, and the features `features` (7 a pixel).
DenoiserInput noisy_halves(const std::vector<float>& truth, const std::vector<float>& features, float sigma,
                           unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, sigma);
    DenoiserInput in{Planes(k_size, k_size, 3), Planes(k_size, k_size, 3), Planes(k_size, k_size, 3),
                     Planes(k_size, k_size, 3), Planes(k_size, k_size, 7, features)};
    for (size_t i = 0; i < truth.size(); ++i) {
        in.even.values[i] = truth[i] + noise(rng);
        in.odd.values[i] = truth[i] + noise(rng);
        in.even_variance.values[i] = in.odd_variance.values[i] = sigma * sigma;
    }
    return in;
}

std::vector<float> constant(float value, int channels) {
    return std::vector<float>(size_t(k_size) * k_size * channels, value);
}

// Left of column k_size / 2 dark, right of it bright, in the colour and in one feature: the
// albedo (features 0-2) or the normal (3-5), which turns from +z to +x there.
struct Step {
    std::vector<float> truth = constant(0.2f, 3), features = constant(0.0f, 7);
    explicit Step(int first_feature = 0) {
        for (int y = 0; y < k_size; ++y)
            for (int x = 0; x < k_size; ++x) {
                const size_t i = size_t(y) * k_size + x;
                const bool bright = x >= k_size / 2;
                if (first_feature == 3) features[7 * i + (bright ? 3 : 5)] = 1.0f;
                if (!bright) continue;
                for (int c = 0; c < 3; ++c) truth[3 * i + c] = 0.8f;
                if (first_feature == 0)
                    for (int c = 0; c < 3; ++c) features[7 * i + c] = 1.0f;
            }
    }
};

double mean_of(const std::vector<float>& v) {
    double s = 0.0;
    for (float x : v) s += x;
    return s / double(v.size());
}

}  // namespace

TEST(Denoiser, KeepsAConstantImagesMeanWithinItsNoiseAndLowersItsVariance) {
    const float sigma = 0.1f;
    const DenoiserInput in = noisy_halves(constant(0.5f, 3), constant(0.0f, 7), sigma, 1);
    const Planes out = nfor_denoise(in);
    double noisy_mean = 0.0, variance = 0.0;
    for (size_t i = 0; i < out.values.size(); ++i) noisy_mean += 0.5 * (in.even.values[i] + in.odd.values[i]);
    noisy_mean /= double(out.values.size());
    const double mean = mean_of(out.values);
    for (float v : out.values) variance += (v - mean) * (v - mean);
    variance /= double(out.values.size());
    // The input's mean has a standard error of sigma / sqrt(2 N); the denoiser's weights are
    // positive averages of it, so its mean moves by less than that noise.
    const double standard_error = sigma / std::sqrt(2.0 * out.values.size());
    EXPECT_NEAR(mean, 0.5, 4.0 * standard_error);
    EXPECT_NEAR(mean, noisy_mean, 4.0 * standard_error);
    EXPECT_LT(variance, 0.05 * sigma * sigma / 2.0) << "the noisy mean's variance is sigma^2 / 2";
}

class DenoiserEdge : public ::testing::TestWithParam<int> {};

TEST_P(DenoiserEdge, DoesNotBlurAcrossAFeatureEdge) {
    const Step step(GetParam());
    // Noise of the step's height: the colour alone cannot place the edge (without the feature's
    // step the same image blurs over 7 columns), the feature must.
    const Planes out = nfor_denoise(noisy_halves(step.truth, step.features, 0.6f, 2));
    // Along every row, the columns whose mean over the rows lies between 10 % and 90 % of the
    // step: at most 2 (the step's width), and the plateaus keep their levels.
    int transition = 0;
    for (int x = 0; x < k_size; ++x) {
        double column = 0.0;
        for (int y = 0; y < k_size; ++y) column += out.at(x, y)[1];
        column /= k_size;
        const double fraction = (column - 0.2) / 0.6;
        transition += fraction > 0.1 && fraction < 0.9;
    }
    EXPECT_LE(transition, 2);
    EXPECT_NEAR(out.at(4, k_size / 2)[0], 0.2, 0.05);
    EXPECT_NEAR(out.at(k_size - 5, k_size / 2)[0], 0.8, 0.05);
}

INSTANTIATE_TEST_SUITE_P(AlbedoAndNormal, DenoiserEdge, ::testing::Values(0, 3),
                         [](const ::testing::TestParamInfo<int>& info) {
                             return info.param == 0 ? "Albedo" : "Normal";
                         });

TEST(Denoiser, IsFiniteOnABlackImageWithoutNoise) {
    DenoiserInput in{Planes(k_size, k_size, 3), Planes(k_size, k_size, 3), Planes(k_size, k_size, 3),
                     Planes(k_size, k_size, 3), Planes(k_size, k_size, 7)};
    const Planes out = nfor_denoise(in);
    for (float v : out.values) ASSERT_EQ(v, 0.0f);
}

TEST(Denoiser, GivesTheSameResultOnAnyNumberOfThreads) {
    const Step step;
    const DenoiserInput in = noisy_halves(step.truth, step.features, 0.2f, 3);
    Planes one, many;
    {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = nfor_denoise(in);
    }
    {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 4);
        many = nfor_denoise(in);
    }
    EXPECT_EQ(one.values, many.values);
}

TEST(Denoiser, LeastSquaresIsExactAndDropsWhatTheWindowCannotDetermine) {
    // y = 1 + 2 u - 3 v in each channel over a 3 x 3 grid of (u, v), and a fourth regressor
    // equal to u (collinear): the fit is exact, and the collinear one gets no weight.
    const int d = 4;
    std::vector<double> A(d * d, 0.0), b(d * 3, 0.0), beta;
    for (int u = -1; u <= 1; ++u)
        for (int v = -1; v <= 1; ++v) {
            const double row[d] = {1.0, double(u), double(v), double(u)}, y = 1.0 + 2.0 * u - 3.0 * v;
            for (int i = 0; i < d; ++i) {
                for (int j = 0; j < d; ++j) A[i * d + j] += row[i] * row[j];
                for (int c = 0; c < 3; ++c) b[i * 3 + c] += row[i] * y;
            }
        }
    solve_normal_equations(A, b, d, beta);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(beta[0 * 3 + c], 1.0, 1e-12);
        EXPECT_NEAR(beta[1 * 3 + c], 2.0, 1e-12);
        EXPECT_NEAR(beta[2 * 3 + c], -3.0, 1e-12);
        EXPECT_EQ(beta[3 * 3 + c], 0.0);
    }
}

TEST(Denoiser, SparseWindowsReproduceALinearImageAndKeepAnOutlierNoneWeighs) {
    // A linear ramp in x and y with a flat feature: every window's first-order fit is exact, at
    // any stride of the windows. One outlier at odd coordinates, which the windows around its
    // neighbours all but ignore, keeps its own colour at stride 2 as its own window keeps it at 1.
    Planes image(k_size, k_size, 3), variance(k_size, k_size, 3), features(k_size, k_size, 7);
    for (int y = 0; y < k_size; ++y)
        for (int x = 0; x < k_size; ++x)
            for (int c = 0; c < 3; ++c) {
                image.at(x, y)[c] = 0.1f + 0.01f * x + 0.02f * y;
                variance.at(x, y)[c] = 1e-2f;
            }
    const NlMeansWindow window{3, 9, 1.0f};
    for (const int stride : {1, 2}) {
        const Planes fit = collaborative_regression(image, image, variance, features, window, stride);
        for (size_t i = 0; i < fit.values.size(); ++i) ASSERT_NEAR(fit.values[i], image.values[i], 1e-4) << stride;
    }
    Planes outlier = image;
    for (int c = 0; c < 3; ++c) outlier.at(21, 13)[c] = 50.0f;
    for (const int stride : {1, 2}) {
        const Planes fit = collaborative_regression(outlier, outlier, variance, features, window, stride);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(fit.at(21, 13)[c], 50.0f, 0.5f) << stride;
    }
}
