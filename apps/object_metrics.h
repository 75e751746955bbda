// How an image of an object agrees with its reference locally, beyond the mean: the speckle
// (isolated pixels far from their neighbours) and the agreement of 8x8-pixel blocks, over the
// object's pixels: those where the reference's luminance, median-filtered over 3x3 pixels,
// exceeds 1 % of its 99th percentile.
// These are the translucent-object targets of BENCHMARKS.md ("at most 0.1 % speckle, 95 % of
// the blocks within 10 %").
#pragma once
#include <cstddef>
#include <vector>

namespace pivol {

struct ObjectMetrics {
    size_t object_pixels = 0;
    // Of the object's pixels, those whose luminance differs by more than 50 % from the median of
    // the object pixels of their 3x3 neighbourhood (at least 5 of them); on the outline (where
    // the neighbourhood leaves the object) from that median times the reference pixel's own
    // ratio to its neighbours' median, so a silhouette's partly covered pixels are none.
    double speckle_fraction = 0.0;
    // The same over the interior alone (pixels whose 3x3 neighbourhood lies wholly in the object),
    // where the reference is not asked: the outline's expectation carries the reference's own
    // noise, which a reference of a few hundred samples per pixel makes most of the count.
    size_t interior_pixels = 0;
    double interior_speckle_fraction = 0.0;
    // Of the 8x8 blocks that lie wholly in the object, those whose mean is within 10 % of the
    // reference's block mean in every channel.
    size_t blocks = 0;
    double blocks_within_10_percent = 0.0;
};

// Both images interleaved RGB of width x height; throws std::invalid_argument otherwise.
ObjectMetrics object_metrics(const std::vector<float>& image, const std::vector<float>& reference, int width,
                             int height);

}  // namespace pivol
