// NL-means weights by summed-area tables of the per-pixel distances over each window offset.
#include "core/denoise/nl_means.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/base/parallel.h"
#include "core/base/vector_clones.h"
#include "core/denoise/flat_neighbourhoods.h"

namespace pivol {

namespace {

constexpr float k_epsilon = 1e-10f;       // keeps noise-free pixels' distances finite
constexpr float k_distance_clamp = 1e4f;  // beyond it the weight is 0 in float anyway
constexpr int k_max_channels = 8;
constexpr float k_infinity_f = std::numeric_limits<float>::infinity();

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

// Each row in two passes: the per-pixel distances over the row's pixels and channels at once
// (their channels interleaved as in the planes, so the loop runs over contiguous floats and
// vectorises), then the running sums.
PIVOL_VECTOR_CLONES void fill_distance_tables(const Planes& guide, const Planes& variance, int dx, int dy,
                                              DistanceTables& t, std::vector<float>& row_distances) {
    const int C = guide.channels, w = t.region.width() + 1, h = t.region.height() + 1;
    const size_t n = size_t(t.region.width()) * C;
    t.sums.assign(size_t(w) * h * C, 0.0);
    row_distances.resize(n);
    float* d = row_distances.data();
    for (int y = t.region.y0; y < t.region.y1; ++y) {
        const float *gp = guide.at(t.region.x0, y), *gq = guide.at(t.region.x0 + dx, y + dy);
        const float *vp = variance.at(t.region.x0, y), *vq = variance.at(t.region.x0 + dx, y + dy);
        for (size_t i = 0; i < n; ++i) {
            const float diff = gp[i] - gq[i];
            const float distance = (diff * diff - (vp[i] + std::min(vp[i], vq[i]))) / (k_epsilon + (vp[i] + vq[i]));
            d[i] = std::min(distance, k_distance_clamp);
        }
        double row[k_max_channels] = {};
        const size_t out = (size_t(y - t.region.y0 + 1) * w + 1) * C, above = out - size_t(w) * C;
        for (size_t i = 0; i < n; i += C)
            for (int c = 0; c < C; ++c) {
                row[c] += d[i + c];
                t.sums[out + i + c] = t.sums[above + i + c] + row[c];
            }
    }
}

// The distance at centre (x, y): the largest channel's mean over its patch, clipped to the tables.
float patch_distance(const DistanceTables& tables, int x, int y, int F) {
    const PixelRect patch = PixelRect{x, y, x + 1, y + 1}.grown(F).intersected(tables.region);
    const double area = double(patch.width()) * patch.height();
    double distance = 0.0;
    for (int c = 0; c < tables.channels; ++c) distance = std::max(distance, tables.box(patch, c) / area);
    return float(std::max(distance, 0.0));
}

// patch_distance for the centres x0 <= x < x1 of row y, whose patches lie whole in the tables:
// the boxes of a row of centres, every channel, in one loop over contiguous sums (the same
// additions in the same order), then each centre's largest over the patch's area.
PIVOL_VECTOR_CLONES void interior_distances(const DistanceTables& tables, int x0, int x1, int y, int F, float* row,
                                            std::vector<double>& boxes) {
    const int C = tables.channels, w = tables.region.width() + 1;
    const size_t n = size_t(x1 - x0) * C;
    boxes.resize(n);
    const size_t first = size_t(x0 - F - tables.region.x0) * C, across = size_t(2 * F + 1) * C;
    const double* below = &tables.sums[size_t(y + F + 1 - tables.region.y0) * w * C + first];
    const double* above = &tables.sums[size_t(y - F - tables.region.y0) * w * C + first];
    for (size_t i = 0; i < n; ++i) boxes[i] = below[i + across] - below[i] - above[i + across] + above[i];
    const double area = double(2 * F + 1) * (2 * F + 1);
    for (int x = x0; x < x1; ++x) {
        const double* b = &boxes[size_t(x - x0) * C];
        double largest = b[0];
        for (int c = 1; c < C; ++c) largest = std::max(largest, b[c]);
        row[x] = float(std::max(0.0, largest / area));
    }
}

// A flat pixel of the tile keeps its value (FlatNeighbourhoods); the others' bounds, where the
// distances are needed.
PixelRect keep_flat_pixels(const FlatNeighbourhoods& flat, const Planes& image, const PixelRect& tile, Planes& result) {
    PixelRect filtered = PixelRect::nothing();
    for (int y = tile.y0; y < tile.y1; ++y)
        for (int x = tile.x0; x < tile.x1; ++x) {
            if (flat.flat(x, y))
                std::copy_n(image.at(x, y), image.channels, result.at(x, y));
            else
                filtered = filtered.including(x, y);
        }
    return filtered;
}

}  // namespace

PIVOL_VECTOR_CLONES void nl_means_distances(const Planes& guide, const Planes& variance, const PixelRect& rect,
                                            int stride, int dx, int dy, int patch_radius, std::vector<float>& distances,
                                            NlMeansScratch& scratch) {
    const int W = guide.width, H = guide.height;
    if (guide.channels > k_max_channels) throw std::invalid_argument("an NL-means guide of more than 8 channels");
    distances.assign(size_t(rect.width()) * rect.height(), k_infinity_f);
    // Pixels u with u and u + (dx, dy) both in the image: where distances exist.
    const PixelRect valid = PixelRect{0, 0, W, H}.intersected(PixelRect{0, 0, W, H}.shifted(-dx, -dy));
    DistanceTables tables{rect.grown(patch_radius).intersected(valid), guide.channels, scratch.distance_sums};
    if (tables.region.empty()) return;
    fill_distance_tables(guide, variance, dx, dy, tables, scratch.row_distances);
    const PixelRect centres = rect.intersected(valid);
    const int F = patch_radius;
    const PixelRect& region = tables.region;
    for (int y = centres.first_y(stride); y < centres.y1; y += stride) {
        float* row = &distances[size_t(y - rect.y0) * rect.width() - rect.x0];
        int x = centres.first_x(stride);
        // The centres whose patches lie whole in the tables, all at once (stride 1).
        if (stride == 1 && y - F >= region.y0 && y + F + 1 <= region.y1) {
            const int inner0 = std::max(x, region.x0 + F), inner1 = std::min(centres.x1, region.x1 - F);
            for (; x < inner0; ++x) row[x] = patch_distance(tables, x, y, F);
            if (inner0 < inner1) {
                interior_distances(tables, inner0, inner1, y, F, row, scratch.row_boxes);
                x = inner1;
            }
        }
        for (; x < centres.x1; x += stride) row[x] = patch_distance(tables, x, y, F);
    }
}

Planes nl_means_filter(const Planes& image, const Planes& guide, const Planes& variance, const NlMeansWindow& window) {
    const int R = window.search_radius;
    Planes result(image.width, image.height, image.channels);
    const FlatNeighbourhoods flat(image, guide, variance, window.patch_radius, R);
    const TileGrid tiles(image.width, image.height, k_denoiser_tile);
    parallel_for_index(0, tiles.count(), [&](int t) {
        const PixelRect tile = tile_rect(tiles, t);
        const PixelRect filtered = keep_flat_pixels(flat, image, tile, result);
        if (filtered.empty()) return;
        std::vector<float> distances, total(size_t(filtered.width()) * filtered.height(), 0.0f);
        NlMeansScratch scratch;
        std::vector<double> sums(total.size() * image.channels, 0.0);
        for (int dy = -R; dy <= R; ++dy)
            for (int dx = -R; dx <= R; ++dx) {
                nl_means_distances(guide, variance, filtered, 1, dx, dy, window.patch_radius, distances, scratch);
                for (int y = filtered.y0; y < filtered.y1; ++y)
                    for (int x = filtered.x0; x < filtered.x1; ++x) {
                        const size_t i = size_t(y - filtered.y0) * filtered.width() + (x - filtered.x0);
                        // In float, the weight's own precision (std::exp of a double cost twice as much).
                        const float weight = nl_means_weight(distances[i], window.k);
                        if (weight == 0.0f) continue;
                        total[i] += weight;
                        const float* q = image.at(x + dx, y + dy);
                        for (int c = 0; c < image.channels; ++c) sums[i * image.channels + c] += weight * q[c];
                    }
            }
        for (int y = filtered.y0; y < filtered.y1; ++y)
            for (int x = filtered.x0; x < filtered.x1; ++x) {
                if (flat.flat(x, y)) continue;
                const size_t i = size_t(y - filtered.y0) * filtered.width() + (x - filtered.x0);
                for (int c = 0; c < image.channels; ++c)
                    result.at(x, y)[c] = float(sums[i * image.channels + c] / total[i]);
            }
    });
    return result;
}

}  // namespace pivol
