// The denoiser's images: float planes of one or more channels, interleaved, row by row, and the
// rectangles of pixels it works on.
#pragma once
#include <algorithm>
#include <vector>

#include "core/base/tile_grid.h"

namespace pivol {

struct Planes {
    int width = 0, height = 0, channels = 0;
    std::vector<float> values;  // width*height*channels

    Planes() = default;
    Planes(int width_, int height_, int channels_)
        : width(width_), height(height_), channels(channels_), values(size_t(width_) * height_ * channels_, 0.0f) {}
    Planes(int width_, int height_, int channels_, std::vector<float> values_)
        : width(width_), height(height_), channels(channels_), values(std::move(values_)) {}
    float* at(int x, int y) { return values.data() + (size_t(y) * width + x) * channels; }
    const float* at(int x, int y) const { return values.data() + (size_t(y) * width + x) * channels; }
};

// Pixels [x0, x1) x [y0, y1).
struct PixelRect {
    int x0, y0, x1, y1;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    PixelRect grown(int by) const { return {x0 - by, y0 - by, x1 + by, y1 + by}; }
    PixelRect clipped(int w, int h) const {
        return {std::max(x0, 0), std::max(y0, 0), std::min(x1, w), std::min(y1, h)};
    }
    PixelRect shifted(int dx, int dy) const { return {x0 + dx, y0 + dy, x1 + dx, y1 + dy}; }
    PixelRect intersected(const PixelRect& o) const {
        return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
    }
    // The smallest rectangle holding it and pixel (x, y); an empty one (`nothing()`) becomes the pixel.
    PixelRect including(int x, int y) const {
        if (empty()) return {x, y, x + 1, y + 1};
        return {std::min(x0, x), std::min(y0, y), std::max(x1, x + 1), std::max(y1, y + 1)};
    }
    static PixelRect nothing() { return {0, 0, 0, 0}; }
    // The first of its columns (rows) at or after x0 (y0) that is a multiple of `stride`; x0, y0 >= 0.
    int first_x(int stride) const { return (x0 + stride - 1) / stride * stride; }
    int first_y(int stride) const { return (y0 + stride - 1) / stride * stride; }
};

// Tile `tile` of `grid` as a rectangle. The denoiser's passes run over the tiles of edge
// k_denoiser_tile in parallel, each writing only its own pixels or its own buffer, so their
// results do not depend on the number of threads.
constexpr int k_denoiser_tile = 32;
inline PixelRect tile_rect(const TileGrid& grid, int tile) {
    return {grid.x0(tile), grid.y0(tile), grid.x1(tile), grid.y1(tile)};
}

}  // namespace pivol
