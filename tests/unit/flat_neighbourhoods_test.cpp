// The denoiser's shortcut where an image is one noise-free value (core/denoise/flat_neighbourhoods.h):
// its uniformity test against a pixel-by-pixel check of every box, and NFOR's result with the
// shortcut against the same image computed in full.
#include "core/denoise/flat_neighbourhoods.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/denoise/nfor.h"

using namespace pivol;

namespace {

bool uniform_by_pixels(const Planes& p, PixelRect box) {
    box = box.clipped(p.width, p.height);
    for (int y = box.y0; y < box.y1; ++y)
        for (int x = box.x0; x < box.x1; ++x)
            for (int c = 0; c < p.channels; ++c)
                if (!(p.at(x, y)[c] == p.at(box.x0, box.y0)[c])) return false;
    return true;
}

}  // namespace

TEST(FlatNeighbourhoods, UniformBoxesAreThoseWhosePixelsAllAgree) {
    // Mostly one value, with a few pixels of another in either channel and a NaN, so that boxes of
    // every kind occur; every box of the image, including boxes that reach past its edges.
    const int w = 13, h = 9;
    Planes p(w, h, 2);
    std::mt19937 rng(5);
    for (float& v : p.values) v = rng() % 12 == 0 ? 1.0f : 0.5f;
    p.at(9, 6)[1] = std::numeric_limits<float>::quiet_NaN();
    const UniformAreas areas(p);
    int uniform = 0, boxes = 0;
    for (int y0 = -1; y0 < h; ++y0)
        for (int y1 = y0 + 1; y1 <= h + 1; ++y1)
            for (int x0 = -1; x0 < w; ++x0)
                for (int x1 = x0 + 1; x1 <= w + 1; ++x1) {
                    const PixelRect box{x0, y0, x1, y1};
                    ASSERT_EQ(areas.uniform(box), uniform_by_pixels(p, box))
                        << x0 << " " << y0 << " " << x1 << " " << y1;
                    uniform += areas.uniform(box);
                    ++boxes;
                }
    EXPECT_GT(uniform, boxes / 20) << "the image should hold uniform boxes of many sizes";
    EXPECT_LT(uniform, boxes / 2);
    EXPECT_FALSE(areas.uniform({9, 6, 10, 7})) << "a NaN equals nothing, itself included";
    EXPECT_FALSE(areas.zero({0, 0, 1, 1})) << "uniform, not zero";
    EXPECT_TRUE(UniformAreas(Planes(w, h, 3)).zero({2, 2, 8, 7}));
}

TEST(FlatNeighbourhoods, NforGivesWithTheShortcutWhatItComputesInFull) {
    // A noise-free background of 0.2 (a sky) around a noisy square of the same mean and another
    // albedo, whose patches are within the noise of the background's, so that windows over the
    // square weigh the background and the background's weights count: NFOR takes the shortcut on
    // the background. The same image with a background variance of 1e-30, whose NL-means
    // distances are still 0 (exp(0) = 1) but which is not flat, is filtered in full: the same.
    const int size = 72, lo = 28, hi = 44;
    DenoiserInput in{Planes(size, size, 3), Planes(size, size, 3), Planes(size, size, 3), Planes(size, size, 3),
                     Planes(size, size, 7)};
    std::mt19937 rng(11);
    std::normal_distribution<float> noise(0.0f, 0.1f);
    for (Planes* half : {&in.even, &in.odd}) std::fill(half->values.begin(), half->values.end(), 0.2f);
    for (int y = lo; y < hi; ++y)
        for (int x = lo; x < hi; ++x)
            for (int c = 0; c < 3; ++c) {
                in.even.at(x, y)[c] = 0.2f + noise(rng);
                in.odd.at(x, y)[c] = 0.2f + noise(rng);
                in.even_variance.at(x, y)[c] = in.odd_variance.at(x, y)[c] = 0.01f;
                in.features.at(x, y)[c] = 0.8f;  // the square's albedo
            }
    const FlatNeighbourhoods flat(in.even, in.odd, in.odd_variance, 3, 9);
    EXPECT_TRUE(flat.flat(0, 0));
    EXPECT_TRUE(flat.flat(lo - 13, lo));
    EXPECT_FALSE(flat.flat(lo - 12, lo)) << "its patches reach the square";
    DenoiserInput in_full = in;
    for (Planes* v : {&in_full.even_variance, &in_full.odd_variance})
        for (float& x : v->values) x = x == 0.0f ? 1e-30f : x;
    const Planes shortcut = nfor_denoise(in), full = nfor_denoise(in_full);
    double largest = 0.0;
    for (size_t i = 0; i < full.values.size(); ++i)
        largest = std::max(largest, double(std::abs(shortcut.values[i] - full.values[i])));
    EXPECT_LT(largest, 1e-6) << largest;
}
