// The denoised image written beside an unbiased one: OUT.denoised.exr (and its PNG), from a
// film with feature buffers (`pivol render --denoise`) or from an EXR rendered with them
// (`pivol denoise`), by NFOR (core/denoise/nfor.h). The unbiased image is never touched.
#pragma once
#include <string>

#include "core/denoise/nfor.h"
#include "core/image/film.h"
#include "core/image/image_io.h"

namespace pivol {

// out/milk.exr -> out/milk.denoised.exr (the same for a .png).
std::string denoised_path(const std::string& path);

// The denoiser's input from a film with feature buffers. A pixel whose samples are all of one
// parity (a single one) gives that half to both, so the denoiser leaves it unchanged.
DenoiserInput denoiser_input(const Film& film);
// The same from an EXR's layers (film_state.h), `image` being what read_exr gave of it (its size
// and header): throws InputError naming the file and the first missing layer, or a header that
// records fewer than 2 samples per pixel.
DenoiserInput read_denoiser_input(const std::string& path, const ImageRGB& image);

struct DenoisedOutputs {
    std::string exr, png;   // png empty: none
    double exposure = 0.0;  // of the PNG, in stops
};
struct DenoisedImage {
    Planes image;  // RGB
    double seconds;
    ImageMetadata metadata;  // the unbiased image's, with pivol:denoiser and pivol:denoiseSeconds
};
// Denoises `input`, an image whose header is `metadata`.
DenoisedImage denoise(const DenoiserInput& input, ImageMetadata metadata);
// The same, and writes the outputs.
DenoisedImage write_denoised(const DenoiserInput& input, const DenoisedOutputs& outputs, ImageMetadata metadata);

}  // namespace pivol
