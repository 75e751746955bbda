// The film: per pixel the sum and sum of squares of the radiance samples and their count, so
// the mean and the variance of the mean come for free. It also records how many samples each
// pixel has taken (discarded ones included), so an interrupted render can be continued exactly
// where each pixel stopped (film_state.h stores all of it losslessly).
//
// Each sum is a double plus the running sum of its rounding errors (Knuth's TwoSum: the error
// of every addition is exact), so the value read, sum + error, is the correctly rounded total
// of the samples whatever order or grouping added them (short of the error term's own rounding,
// some 1e-32 relative). Films of disjoint sample ranges therefore merge into the image one
// run gives, bit for bit (`pivol merge`).
#pragma once
#include <cstdint>
#include <vector>

#include "core/base/color.h"

namespace pivol {

class Film {
public:
    struct Pixel {
        RGB sum, sum_sq;          // the running double sums ...
        RGB sum_err, sum_sq_err;  // ... and the exact rounding errors of their additions
        uint32_t count = 0;       // samples added
        uint32_t taken = 0;       // samples taken: added plus discarded (NaN/Inf/negative)
        bool operator==(const Pixel&) const = default;
    };

    Film(int width, int height);
    // The most a width x height film needs at once, for checking before it is allocated: its
    // pixels, plus the buffers of the largest image written from it: a partial EXR, whose
    // writer holds per pixel the mean and variance (6 floats), 26 words of state
    // (film_state.cpp) and all 32 channels interleaved (image_io.cpp).
    static uint64_t estimate_peak_bytes(int width, int height) {
        return uint64_t(width) * height * (sizeof(Pixel) + (6 + 26 + 32) * sizeof(uint32_t));
    }
    void add_sample(int x, int y, const RGB& value);
    // Every pixel's next sample index becomes `first` (a film of the sample range [first, ...)).
    void start_at_sample(uint32_t first);
    // Adds the samples of `other`, a film of the same size holding a disjoint sample range;
    // each pixel then stands at the later of the two next sample indices.
    void merge(const Film& other);
    // The same for one pixel: adds `samples`, which continue this pixel's from its next sample
    // index (a tile rendered by another process, apps/mpi).
    void merge_pixel(int x, int y, const Pixel& samples) { merge_into(m_pixels[index(x, y)], samples); }
    void discard_sample(int x, int y) { ++m_pixels[index(x, y)].taken; }
    int width() const { return m_width; }
    int height() const { return m_height; }
    RGB mean(int x, int y) const;
    RGB variance_of_mean(int x, int y) const;
    uint32_t count(int x, int y) const { return pixel(x, y).count; }
    // The next sample index of this pixel: samples are taken in order 0, 1, 2, ...
    uint32_t taken(int x, int y) const { return pixel(x, y).taken; }
    uint32_t min_taken() const;
    uint32_t max_taken() const;

    const Pixel& pixel(int x, int y) const { return m_pixels[index(x, y)]; }
    Pixel& pixel(int x, int y) { return m_pixels[index(x, y)]; }

    // Interleaved float RGB of the mean (what goes into the EXR and the PNG).
    std::vector<float> mean_rgb() const;
    std::vector<float> variance_rgb() const;
    bool operator==(const Film& other) const = default;

private:
    size_t index(int x, int y) const { return size_t(y) * m_width + x; }
    static void merge_into(Pixel& p, const Pixel& q);
    std::vector<float> interleave(RGB (Film::*per_pixel)(int, int) const) const;
    int m_width, m_height;
    std::vector<Pixel> m_pixels;
};

}  // namespace pivol
