// NL-means weights by summed-area tables of the per-pixel distances over each window offset.
#include "core/denoise/nl_means.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/base/parallel.h"

namespace pivol {

namespace {

constexpr float k_epsilon = 1e-10f;       // keeps noise-free pixels' distances finite
constexpr float k_distance_clamp = 1e4f;  // beyond it the weight is 0 in float anyway
constexpr int k_max_channels = 8;

// Summed-area tables of each channel's distance over `region`, one row and column of zeros
// first, so that a box's sum is four lookups; `sums` is the caller's, reused offset after offset.
struct DistanceTables {
    PixelRect region;
    int channels;
    std::vector<double>& sums;  // (width + 1) * (height + 1) * channels
    double box(const PixelRect& b, int c) const {
        const int w = region.width() + 1;
        auto at = [&](int x, int y) { return sums[(size_t(y - region.y0) * w + (x - region.x0)) * channels + c]; };
        return at(b.x1, b.y1) - at(b.x0, b.y1) - at(b.x1, b.y0) + at(b.x0, b.y0);
    }
};

void fill_distance_tables(const Planes& guide, const Planes& variance, int dx, int dy, float k, DistanceTables& t) {
    const int C = guide.channels, w = t.region.width() + 1, h = t.region.height() + 1;
    t.sums.assign(size_t(w) * h * C, 0.0);
    for (int y = t.region.y0; y < t.region.y1; ++y) {
        double row[k_max_channels] = {};
        for (int x = t.region.x0; x < t.region.x1; ++x) {
            const float *gp = guide.at(x, y), *gq = guide.at(x + dx, y + dy);
            const float *vp = variance.at(x, y), *vq = variance.at(x + dx, y + dy);
            const size_t out = (size_t(y - t.region.y0 + 1) * w + (x - t.region.x0 + 1)) * C;
            const size_t above = out - size_t(w) * C;
            for (int c = 0; c < C; ++c) {
                const float diff = gp[c] - gq[c];
                const float d =
                    (diff * diff - (vp[c] + std::min(vp[c], vq[c]))) / (k_epsilon + k * k * (vp[c] + vq[c]));
                row[c] += std::min(d, k_distance_clamp);
                t.sums[out + c] = t.sums[above + c] + row[c];
            }
        }
    }
}

}  // namespace

void nl_means_weights(const Planes& guide, const Planes& variance, const PixelRect& rect, int dx, int dy,
                      int patch_radius, float k, std::vector<float>& weights, std::vector<double>& distance_sums) {
    const int W = guide.width, H = guide.height;
    if (guide.channels > k_max_channels) throw std::invalid_argument("an NL-means guide of more than 8 channels");
    weights.assign(size_t(rect.width()) * rect.height(), 0.0f);
    // Pixels u with u and u + (dx, dy) both in the image: where distances exist.
    const PixelRect valid = PixelRect{0, 0, W, H}.intersected(PixelRect{0, 0, W, H}.shifted(-dx, -dy));
    DistanceTables tables{rect.grown(patch_radius).intersected(valid), guide.channels, distance_sums};
    if (tables.region.empty()) return;
    fill_distance_tables(guide, variance, dx, dy, k, tables);
    const PixelRect centres = rect.intersected(valid);
    for (int y = centres.y0; y < centres.y1; ++y)
        for (int x = centres.x0; x < centres.x1; ++x) {
            const PixelRect patch = PixelRect{x, y, x + 1, y + 1}.grown(patch_radius).intersected(tables.region);
            const double area = double(patch.width()) * patch.height();
            double distance = 0.0;
            for (int c = 0; c < guide.channels; ++c) distance = std::max(distance, tables.box(patch, c) / area);
            weights[size_t(y - rect.y0) * rect.width() + (x - rect.x0)] = float(std::exp(-std::max(distance, 0.0)));
        }
}

Planes nl_means_filter(const Planes& image, const Planes& guide, const Planes& variance, const NlMeansWindow& window) {
    const int R = window.search_radius;
    Planes result(image.width, image.height, image.channels);
    const TileGrid tiles(image.width, image.height, k_denoiser_tile);
    parallel_for_index(0, tiles.count(), [&](int t) {
        const PixelRect tile = tile_rect(tiles, t);
        std::vector<float> weights, total(size_t(tile.width()) * tile.height(), 0.0f);
        std::vector<double> distance_sums;
        std::vector<double> sums(total.size() * image.channels, 0.0);
        for (int dy = -R; dy <= R; ++dy)
            for (int dx = -R; dx <= R; ++dx) {
                nl_means_weights(guide, variance, tile, dx, dy, window.patch_radius, window.k, weights, distance_sums);
                for (int y = tile.y0; y < tile.y1; ++y)
                    for (int x = tile.x0; x < tile.x1; ++x) {
                        const size_t i = size_t(y - tile.y0) * tile.width() + (x - tile.x0);
                        if (weights[i] == 0.0f) continue;
                        total[i] += weights[i];
                        const float* q = image.at(x + dx, y + dy);
                        for (int c = 0; c < image.channels; ++c) sums[i * image.channels + c] += weights[i] * q[c];
                    }
            }
        for (int y = tile.y0; y < tile.y1; ++y)
            for (int x = tile.x0; x < tile.x1; ++x) {
                const size_t i = size_t(y - tile.y0) * tile.width() + (x - tile.x0);
                for (int c = 0; c < image.channels; ++c)
                    result.at(x, y)[c] = float(sums[i * image.channels + c] / total[i]);
            }
    });
    return result;
}

}  // namespace pivol
