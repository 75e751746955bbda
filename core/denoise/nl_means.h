// Non-local-means weights on a noisy guide with a known per-pixel variance (Rousselle, Knaus
// and Zwicker 2012, "Adaptive rendering with non-local means filtering"; docs/physics.md 14): the
// weight between pixels p and q is exp(-max(0, d^2)) with d^2 the mean over the patches of
// radius F around them of the squared difference of the guide, less what the two pixels' noise
// alone would give (var_p + min(var_p, var_q)), over k^2 (var_p + var_q); per channel, and the
// largest channel's distance counts, so that an edge seen in any channel is kept.
#pragma once
#include <cmath>
#include <vector>

#include "core/denoise/planes.h"

namespace pivol {

struct NlMeansWindow {
    int patch_radius;   // F
    int search_radius;  // R: the neighbours q = p + (dx, dy), |dx|, |dy| <= R
    float k;            // the bandwidth: larger averages more
};

// The buffers nl_means_distances fills, kept by the caller from one offset to the next.
struct NlMeansScratch {
    std::vector<double> distance_sums;  // the summed-area tables
    std::vector<float> row_distances;   // one row's per-channel distances
    std::vector<double> row_boxes;      // one row's per-channel patch sums
};

// The NL-means distance d^2(p, p + (dx, dy)) at bandwidth k = 1, at least 0, for every pixel p
// of `rect` whose coordinates are both multiples of `stride`, row by row into `distances` (rect's
// size); the weight at bandwidth k is exp(-d^2 / k^2) (nl_means_weight). Infinite at the other
// pixels and where p + (dx, dy) lies outside the image (a weight of 0). `guide` and `variance`
// have the same channels, at most 8.
void nl_means_distances(const Planes& guide, const Planes& variance, const PixelRect& rect, int stride, int dx, int dy,
                        int patch_radius, std::vector<float>& distances, NlMeansScratch& scratch);

inline float nl_means_weight(float distance, float k) { return std::exp(-distance / (k * k)); }

// The NL-means filter of `image` (any channels) with weights from `guide` and its variance:
// each pixel becomes the weighted mean of its window's pixels. Parallel over tiles; the result
// does not depend on the number of threads.
Planes nl_means_filter(const Planes& image, const Planes& guide, const Planes& variance, const NlMeansWindow& window);

}  // namespace pivol
