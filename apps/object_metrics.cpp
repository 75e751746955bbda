// Speckle and block agreement over an object's pixels; see object_metrics.h.
#include "apps/object_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/base/color.h"

namespace pivol {

namespace {

std::vector<double> luminances(const std::vector<float>& rgb) {
    std::vector<double> y(rgb.size() / 3);
    for (size_t i = 0; i < y.size(); ++i) y[i] = RGB(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]).luminance();
    return y;
}

// The median of the pixels of (px, py)'s 3x3 neighbourhood in `y` that `mask` holds (into
// `median`), and how many there are.
size_t neighbourhood_median(const std::vector<double>& y, const std::vector<bool>& mask, int width, int height, int px,
                            int py, std::vector<double>& scratch, double& median) {
    scratch.clear();
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int qx = px + dx, qy = py + dy;
            if (qx < 0 || qy < 0 || qx >= width || qy >= height || !mask[size_t(qy) * width + qx]) continue;
            scratch.push_back(y[size_t(qy) * width + qx]);
        }
    if (scratch.empty()) return 0;
    auto middle = scratch.begin() + scratch.size() / 2;
    std::nth_element(scratch.begin(), middle, scratch.end());
    median = *middle;
    return scratch.size();
}

// The object: where the reference's luminance, median-filtered over 3x3 pixels, exceeds 1 % of
// its 99th percentile. The filter keeps the reference's noise near the threshold from punching
// holes in the object, each of which would make its neighbours outline pixels.
std::vector<bool> object_mask(const std::vector<double>& reference_luminance, int width, int height) {
    std::vector<double> sorted = reference_luminance;
    const size_t rank = size_t(0.99 * double(sorted.size() - 1));
    std::nth_element(sorted.begin(), sorted.begin() + rank, sorted.end());
    const double threshold = 0.01 * sorted[rank];
    const std::vector<bool> image(reference_luminance.size(), true);
    std::vector<bool> mask(reference_luminance.size());
    std::vector<double> scratch;
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) {
            double median = 0.0;
            neighbourhood_median(reference_luminance, image, width, height, px, py, scratch, median);
            mask[size_t(py) * width + px] = threshold > 0.0 && median > threshold;
        }
    return mask;
}

// A pixel is a speckle when it is off what its neighbourhood says it should be by more than half
// the median of its object neighbours (at least 5). Inside the object it should be that median.
// On the outline (a neighbour outside the object) it should be the median scaled by the
// reference pixel's own ratio to its neighbours' median, since a partly covered pixel is darker
// than the rest: against the median alone every such pixel counted (skin_torus's 5,494-spp
// reference against itself: BENCHMARKS.md, "Speckle: the outline no longer counts (issue 11)").
// Inside, the reference is not asked,
// so its own noise does not count.
void count_speckles(const std::vector<double>& y, const std::vector<double>& reference_y, const std::vector<bool>& mask,
                    int width, int height, ObjectMetrics& m) {
    size_t speckles = 0, interior_speckles = 0;
    std::vector<double> scratch;
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) {
            const size_t i = size_t(py) * width + px;
            if (!mask[i]) continue;
            ++m.object_pixels;
            double median = 0.0, reference_median = 0.0;
            const size_t neighbours = neighbourhood_median(y, mask, width, height, px, py, scratch, median);
            if (neighbours < 5) continue;
            double expected = median;
            if (neighbours < 9) {
                neighbourhood_median(reference_y, mask, width, height, px, py, scratch, reference_median);
                if (reference_median > 0.0) expected *= reference_y[i] / reference_median;
            }
            const bool speckle = std::abs(y[i] - expected) > 0.5 * median;
            speckles += speckle;
            if (neighbours == 9) {
                ++m.interior_pixels;
                interior_speckles += speckle;
            }
        }
    m.speckle_fraction = m.object_pixels > 0 ? double(speckles) / double(m.object_pixels) : 0.0;
    m.interior_speckle_fraction = m.interior_pixels > 0 ? double(interior_speckles) / double(m.interior_pixels) : 0.0;
}

}  // namespace

ObjectMetrics object_metrics(const std::vector<float>& image, const std::vector<float>& reference, int width,
                             int height) {
    if (width <= 0 || height <= 0 || image.size() != size_t(width) * height * 3 || reference.size() != image.size())
        throw std::invalid_argument("images differ in size (or are empty)");
    const std::vector<double> reference_y = luminances(reference);
    const std::vector<bool> mask = object_mask(reference_y, width, height);
    ObjectMetrics m;
    count_speckles(luminances(image), reference_y, mask, width, height, m);
    size_t within = 0;
    for (int by = 0; by + 8 <= height; by += 8)
        for (int bx = 0; bx + 8 <= width; bx += 8) {
            double sum[3] = {0, 0, 0}, sum_reference[3] = {0, 0, 0};
            bool inside = true;
            for (int y = by; y < by + 8 && inside; ++y)
                for (int x = bx; x < bx + 8; ++x) {
                    const size_t i = size_t(y) * width + x;
                    inside = inside && mask[i];
                    for (int c = 0; c < 3; ++c) {
                        sum[c] += image[3 * i + c];
                        sum_reference[c] += reference[3 * i + c];
                    }
                }
            if (!inside) continue;
            ++m.blocks;
            bool close = true;
            for (int c = 0; c < 3; ++c) close = close && std::abs(sum[c] - sum_reference[c]) <= 0.1 * sum_reference[c];
            within += close;
        }
    m.blocks_within_10_percent = m.blocks > 0 ? double(within) / double(m.blocks) : 0.0;
    return m;
}

}  // namespace pivol
