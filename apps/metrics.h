// Image error metrics against a reference, on linear RGB: MSE, RMSE, relative MSE with an
// epsilon (the relative MSE pbrt-v4 and Mitsuba 3 report) and per-channel mean bias.
#pragma once
#include <string>
#include <vector>

#include "core/base/color.h"

namespace pivol {

struct ImageMetrics {
    double mse = 0.0;       // mean over pixels and channels of (x - r)^2
    double rmse = 0.0;      // sqrt(mse)
    double rel_mse = 0.0;   // mean of (x - r)^2 / (r + epsilon)^2, pbrt-v4's MRSE
    double mae = 0.0;       // mean |x - r|
    RGB mean_bias;          // per channel mean of (x - r): systematic darkening shows here
    double epsilon = 0.01;  // of rel_mse
};

// Both images interleaved RGB of the same size; throws std::invalid_argument otherwise.
ImageMetrics compare_images(const std::vector<float>& image, const std::vector<float>& reference,
                            double epsilon = 0.01);

// The error a noisy reference adds to every comparison with it: E[(x - r)^2] = (x - E r)^2 +
// Var r, so an image measured against the reference cannot score below the mean variance of
// the reference's pixel means (per metric). `variance` is the variance of each pixel's mean,
// as pivol writes it (variance.R/G/B).
struct ReferenceNoise {
    double mse = 0.0;
    double rel_mse = 0.0;
};
ReferenceNoise reference_noise(const std::vector<float>& reference, const std::vector<float>& variance,
                               double epsilon = 0.01);

RGB channel_means(const std::vector<float>& rgb);

}  // namespace pivol
