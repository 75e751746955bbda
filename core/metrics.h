// Image error metrics against a reference (ECOSYSTEM.md section 6), on linear RGB.
#pragma once
#include <string>
#include <vector>

#include "core/color.h"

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

}  // namespace pivol
