// The film: per pixel the sum and sum of squares of the radiance samples and their count, in
// double, so the mean and the variance of the mean come for free.
#pragma once
#include <cstdint>
#include <vector>

#include "core/color.h"

namespace pivol {

class Film {
public:
    Film(int width, int height);
    void add_sample(int x, int y, const RGB& value);
    int width() const { return m_width; }
    int height() const { return m_height; }
    RGB mean(int x, int y) const;
    RGB variance_of_mean(int x, int y) const;
    uint64_t count(int x, int y) const { return m_pixels[index(x, y)].count; }

    // Interleaved float RGB of the mean (what goes into the EXR and the PNG).
    std::vector<float> mean_rgb() const;
    std::vector<float> variance_rgb() const;
    bool operator==(const Film& other) const;

private:
    struct Pixel {
        RGB sum, sum_sq;
        uint64_t count = 0;
    };
    size_t index(int x, int y) const { return size_t(y) * m_width + x; }
    std::vector<float> interleave(RGB (Film::*per_pixel)(int, int) const) const;
    int m_width, m_height;
    std::vector<Pixel> m_pixels;
};

}  // namespace pivol
