// The film: per pixel the sum and sum of squares of the radiance samples and their count, in
// double, so the mean and the variance of the mean come for free. It also records how many
// samples each pixel has taken (discarded ones included), so an interrupted render can be
// continued exactly where each pixel stopped (film_state.h stores all of it losslessly).
#pragma once
#include <cstdint>
#include <vector>

#include "core/base/color.h"

namespace pivol {

class Film {
public:
    struct Pixel {
        RGB sum, sum_sq;
        uint32_t count = 0;  // samples added
        uint32_t taken = 0;  // samples taken: added plus discarded (NaN/Inf/negative)
        bool operator==(const Pixel&) const = default;
    };

    Film(int width, int height);
    // The most a width x height film needs at once, for checking before it is allocated: its
    // pixels, plus the buffers of the largest image written from it: a partial EXR, whose
    // writer holds per pixel the mean and variance (6 floats), 14 words of state
    // (film_state.cpp) and all 20 channels interleaved (image_io.cpp).
    static uint64_t estimate_peak_bytes(int width, int height) {
        return uint64_t(width) * height * (sizeof(Pixel) + (6 + 14 + 20) * sizeof(uint32_t));
    }
    void add_sample(int x, int y, const RGB& value);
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
    std::vector<float> interleave(RGB (Film::*per_pixel)(int, int) const) const;
    int m_width, m_height;
    std::vector<Pixel> m_pixels;
};

}  // namespace pivol
