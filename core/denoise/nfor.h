// NFOR, the denoiser of `--denoise` and `pivol denoise` (Bitterli et al. 2016, "Nonlinearly
// weighted first-order regression for denoising Monte Carlo renderings"): collaborative
// first-order regressions of each half image on the feature buffers, with NL-means weights
// from the other half (section 5.2), at two bandwidths; per pixel and channel the bandwidth of
// the smaller estimated error, that error estimated from the other half and smoothed (5.3); a
// second regression of the two halves' mean (5.4). The paper's section 5.1, prefiltering the
// features, is left out: pivol's features are those of the camera ray's first hit
// (accel/first_hit_features.h), noisy only where a pixel's footprint straddles an edge.
// Deterministic for any thread count; the result is finite and non-negative.
#pragma once
#include <string>

#include "core/denoise/planes.h"

namespace pivol {

struct DenoiserInput {
    Planes even, odd;                    // RGB: the means of the even- and odd-indexed samples
    Planes even_variance, odd_variance;  // RGB: the variances of those means
    Planes features;                     // any channels: albedo, normal, depth
};

Planes nfor_denoise(const DenoiserInput& input);

// The denoiser and its parameters, for an image's header.
std::string nfor_description();

}  // namespace pivol
