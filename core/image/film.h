// The film: per pixel the sum and sum of squares of the radiance samples and their count, so
// the mean and the variance of the mean come for free. It also records how many samples each
// pixel has taken (discarded ones included), so an interrupted render can be continued exactly
// where each pixel stopped (film_state.h stores all of it losslessly).
//
// Each sum is exact (core/base/exact_sum.h): the correctly rounded total of the samples whatever
// order or grouping added them, so films of disjoint sample ranges merge into the image one run
// gives, bit for bit (`pivol merge`). A film made with feature buffers (feature_buffers.h) keeps
// their sums beside each pixel's, and merges them the same way.
#pragma once
#include <cstdint>
#include <vector>

#include "core/base/color.h"
#include "core/image/feature_buffers.h"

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

    Film(int width, int height, bool with_features = false);
    // The most a width x height film needs at once, for checking before it is allocated: its
    // pixels, plus the buffers of the largest image written from it: a partial EXR, whose
    // writer holds per pixel the mean and variance (6 floats), 26 words of state
    // (film_state.cpp) and all 32 channels interleaved (image_io.cpp).
    // With feature buffers, their sums too, and in the EXR their 19 floats (feature_images()),
    // 41 words of state and those 60 channels interleaved.
    static uint64_t estimate_peak_bytes(int width, int height, bool with_features = false) {
        const uint64_t features = with_features ? sizeof(FeatureSums) + (19 + 41 + 60) * sizeof(uint32_t) : 0;
        return uint64_t(width) * height * (sizeof(Pixel) + (6 + 26 + 32) * sizeof(uint32_t) + features);
    }
    void add_sample(int x, int y, const RGB& value);
    // The same for a film with feature buffers: `features` are the sample's (first_hit_features.h).
    void add_sample(int x, int y, const RGB& value, const PixelFeatures& features);
    // Every pixel's next sample index becomes `first` (a film of the sample range [first, ...)).
    void start_at_sample(uint32_t first);
    // Adds the samples of `other`, a film of the same size holding a disjoint sample range (and
    // feature buffers if this one has them); each pixel then stands at the later of the two next
    // sample indices.
    void merge(const Film& other);
    // The same for one pixel: adds `samples`, which continue this pixel's from its next sample
    // index (a tile rendered by another process, apps/mpi).
    // `features`: their feature sums, for a film with feature buffers.
    void merge_pixel(int x, int y, const Pixel& samples, const FeatureSums* features = nullptr);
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
    bool has_features() const { return !m_features.empty(); }
    const FeatureSums& features(int x, int y) const { return m_features[index(x, y)]; }
    FeatureSums& features(int x, int y) { return m_features[index(x, y)]; }
    // A pixel with no samples, whose next sample index is `next` (a unit of tiles handed out).
    void reset_pixel(int x, int y, uint32_t next);

    // Interleaved float RGB of the mean (what goes into the EXR and the PNG).
    std::vector<float> mean_rgb() const;
    std::vector<float> variance_rgb() const;
    // The viewable feature buffers (a film with them).
    FeatureImages feature_images() const;
    bool operator==(const Film& other) const = default;

private:
    size_t index(int x, int y) const { return size_t(y) * m_width + x; }
    static void merge_into(Pixel& p, const Pixel& q);
    std::vector<float> interleave(RGB (Film::*per_pixel)(int, int) const) const;
    int m_width, m_height;
    std::vector<Pixel> m_pixels;
    std::vector<FeatureSums> m_features;  // empty: no feature buffers
};

}  // namespace pivol
