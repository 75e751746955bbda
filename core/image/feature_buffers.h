// The feature buffers a denoiser reads beside the colour (`--aovs`): per pixel the means over
// its samples of what each sample's camera ray first meets (its albedo, the boundary's outward
// normal and the distance to it, integrators/path/first_hit_features.h) and the mean colour of
// its even- and of its odd-indexed samples, two independent half images from which a denoiser
// estimates its own error (Bitterli et al. 2016, section 5.3). The sums are exact (exact_sum.h),
// so films of disjoint sample ranges merge into the buffers one run gives, bit for bit.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/base/color.h"
#include "core/base/math.h"

namespace pivol {

// One sample's features: all zero where the camera ray meets nothing.
struct PixelFeatures {
    RGB albedo{0.0};
    Vec3 normal{0.0};
    double depth = 0.0;
};

// A pixel's feature sums: the features, then the even-indexed samples' colour.
struct FeatureSums {
    static constexpr int k_values = 10;
    static constexpr int k_albedo = 0, k_normal = 3, k_depth = 6, k_even_colour = 7;
    std::array<double, k_values> sum{}, err{};
    uint32_t even_count = 0;  // samples with an even index among those summed
    bool operator==(const FeatureSums&) const = default;

    // Adds the sample of index `sample_index`, of colour `colour` and features `f`.
    void add(uint32_t sample_index, const RGB& colour, const PixelFeatures& f);
    // Adds the sums of a disjoint set of samples of the same pixel.
    void merge(const FeatureSums& other);
    double total(int value) const { return sum[value] + err[value]; }
};

// The viewable buffers of a whole film, interleaved per pixel.
struct FeatureImages {
    std::vector<float> albedo, normal;               // RGB; XYZ
    std::vector<float> depth;                        // one value a pixel
    std::vector<float> even, odd;                    // RGB: the mean of the even- and of the odd-indexed samples
    std::vector<float> even_variance, odd_variance;  // RGB: the variances of those means
};

}  // namespace pivol
