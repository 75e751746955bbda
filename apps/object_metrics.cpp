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

std::vector<bool> object_mask(const std::vector<double>& reference_luminance) {
    std::vector<double> sorted = reference_luminance;
    const size_t rank = size_t(0.99 * double(sorted.size() - 1));
    std::nth_element(sorted.begin(), sorted.begin() + rank, sorted.end());
    const double threshold = 0.01 * sorted[rank];
    std::vector<bool> mask(reference_luminance.size());
    for (size_t i = 0; i < mask.size(); ++i) mask[i] = threshold > 0.0 && reference_luminance[i] > threshold;
    return mask;
}

double speckle_fraction(const std::vector<double>& y, const std::vector<bool>& mask, int width, int height,
                        size_t& object_pixels) {
    size_t speckles = 0;
    object_pixels = 0;
    std::vector<double> neighbourhood;
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) {
            if (!mask[size_t(py) * width + px]) continue;
            ++object_pixels;
            neighbourhood.clear();
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int qx = px + dx, qy = py + dy;
                    if (qx < 0 || qy < 0 || qx >= width || qy >= height || !mask[size_t(qy) * width + qx]) continue;
                    neighbourhood.push_back(y[size_t(qy) * width + qx]);
                }
            if (neighbourhood.size() < 5) continue;
            auto middle = neighbourhood.begin() + neighbourhood.size() / 2;
            std::nth_element(neighbourhood.begin(), middle, neighbourhood.end());
            const double median = *middle;
            if (std::abs(y[size_t(py) * width + px] - median) > 0.5 * median) ++speckles;
        }
    return object_pixels > 0 ? double(speckles) / double(object_pixels) : 0.0;
}

}  // namespace

ObjectMetrics object_metrics(const std::vector<float>& image, const std::vector<float>& reference, int width,
                             int height) {
    if (width <= 0 || height <= 0 || image.size() != size_t(width) * height * 3 || reference.size() != image.size())
        throw std::invalid_argument("images differ in size (or are empty)");
    const std::vector<bool> mask = object_mask(luminances(reference));
    ObjectMetrics m;
    m.speckle_fraction = speckle_fraction(luminances(image), mask, width, height, m.object_pixels);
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
