// A film's complete accumulation state (double sums, sums of squares, counts and per-pixel
// sample indices) as EXR uint channels beside the viewable mean, so `--resume` can continue an
// interrupted render exactly: the resumed image equals an uninterrupted one bit for bit.
#pragma once
#include <string>

#include "apps/sample_ranges.h"
#include "core/image/film.h"
#include "core/image/image_io.h"

namespace pivol {

// Writes the mean (R,G,B), the variance of the mean (variance.R/G/B), a film's feature buffers
// (albedo.R/G/B, normal.X/Y/Z, Z, and the half images even.R/G/B, odd.R/G/B with their
// even.variance.R/G/B, odd.variance.R/G/B) and, with
// `with_state`, the state channels (state.*).
void write_film_exr(const std::string& path, const Film& film, const ImageMetadata& metadata, bool with_state);

struct StoredFilm {
    Film film;
    ImageMetadata metadata;
    std::vector<SampleRange> ranges;  // its header's pivol:samples; without one, 0 to its last sample
};
// Reads a film written with its state. Throws std::runtime_error, naming the pixel and the
// channel, if the file has none or holds a state no render writes: a sum that is not finite or
// negative (negative samples are discarded), sums without samples, a pixel past its last
// sample, more samples than its sample ranges hold below its next sample index, or a header
// whose pivol:samples is not a list of ranges.
StoredFilm read_film_state(const std::string& path);

}  // namespace pivol
