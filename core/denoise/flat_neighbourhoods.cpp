// Uniform rectangles by summed-area tables of the changes between neighbouring pixels.
#include "core/denoise/flat_neighbourhoods.h"

#include <algorithm>

namespace pivol {

namespace {

bool same_pixel(const float* a, const float* b, int channels) {
    for (int c = 0; c < channels; ++c)
        if (!(a[c] == b[c])) return false;
    return true;
}

}  // namespace

UniformAreas::UniformAreas(const Planes& planes) : planes_(planes) {
    const int W = planes.width, H = planes.height, C = planes.channels, w = W + 1;
    right_changes_.assign(size_t(w) * (H + 1), 0);
    down_changes_.assign(size_t(w) * (H + 1), 0);
    not_numbers_.assign(size_t(w) * (H + 1), 0);
    for (int y = 0; y < H; ++y) {
        int32_t right_row = 0, down_row = 0, nan_row = 0;
        for (int x = 0; x < W; ++x) {
            const float* p = planes.at(x, y);
            right_row += x + 1 < W && !same_pixel(p, planes.at(x + 1, y), C);
            down_row += y + 1 < H && !same_pixel(p, planes.at(x, y + 1), C);
            nan_row += !same_pixel(p, p, C);
            const size_t at = size_t(y + 1) * w + (x + 1), above = at - w;
            right_changes_[at] = right_changes_[above] + right_row;
            down_changes_[at] = down_changes_[above] + down_row;
            not_numbers_[at] = not_numbers_[above] + nan_row;
        }
    }
}

int32_t UniformAreas::count(const std::vector<int32_t>& table, const PixelRect& box) const {
    if (box.empty()) return 0;
    const size_t w = size_t(planes_.width) + 1;
    auto at = [&](int x, int y) { return table[size_t(y) * w + x]; };
    return at(box.x1, box.y1) - at(box.x0, box.y1) - at(box.x1, box.y0) + at(box.x0, box.y0);
}

// Uniform when no pixel differs from its right neighbour within the box (the last column has
// none inside it) nor from its lower one (the last row), and none is NaN.
bool UniformAreas::uniform(PixelRect box) const {
    box = box.clipped(planes_.width, planes_.height);
    if (box.empty()) return true;
    return count(right_changes_, {box.x0, box.y0, box.x1 - 1, box.y1}) == 0 &&
           count(down_changes_, {box.x0, box.y0, box.x1, box.y1 - 1}) == 0 && count(not_numbers_, box) == 0;
}

bool UniformAreas::zero(PixelRect box) const {
    if (!uniform(box)) return false;
    box = box.clipped(planes_.width, planes_.height);
    if (box.empty()) return true;
    const float* v = planes_.at(box.x0, box.y0);
    return std::all_of(v, v + planes_.channels, [](float c) { return c == 0.0f; });
}

FlatNeighbourhoods::FlatNeighbourhoods(const Planes& image, const Planes& guide, const Planes& variance,
                                       int patch_radius, int search_radius)
    : image_(image), guide_(guide), variance_(variance), patch_radius_(patch_radius), search_radius_(search_radius) {}

bool FlatNeighbourhoods::flat(int x, int y) const {
    const PixelRect pixel{x, y, x + 1, y + 1};
    const PixelRect reach = pixel.grown(search_radius_ + patch_radius_);
    return image_.uniform(pixel.grown(search_radius_)) && guide_.uniform(reach) && variance_.zero(reach);
}

}  // namespace pivol
