// Square tiles enumerated row by row, so that a tile's index is its identity (the render loop's
// progress, resume and distribution; the denoiser's parallel passes); the last row and column
// are cut to the image.
#pragma once
#include <algorithm>

namespace pivol {

struct TileGrid {
    int width, height, size, tiles_x, tiles_y;
    TileGrid(int width_, int height_, int size_)
        : width(width_),
          height(height_),
          size(size_),
          tiles_x((width_ + size_ - 1) / size_),
          tiles_y((height_ + size_ - 1) / size_) {}
    int count() const { return tiles_x * tiles_y; }
    int x0(int tile) const { return (tile % tiles_x) * size; }
    int y0(int tile) const { return (tile / tiles_x) * size; }
    int x1(int tile) const { return std::min(x0(tile) + size, width); }
    int y1(int tile) const { return std::min(y0(tile) + size, height); }
};

}  // namespace pivol
