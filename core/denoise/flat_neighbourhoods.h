// Where the denoiser has nothing to do: pixels whose whole neighbourhood holds one colour and one
// noise-free guide value (a black background, a sky of one radiance). There every NL-means weight
// is exp(0) = 1 (nl_means.h: equal patches without noise are at distance 0) and a weighted mean,
// or a first-order fit, of a constant is that constant, so a filter or a regression can write the
// answer without computing a distance.
#pragma once
#include <cstdint>
#include <vector>

#include "core/denoise/planes.h"

namespace pivol {

// Whether a rectangle of `planes` holds one value in every channel (NaN never equals itself, so a
// box holding one is never uniform), in constant time: summed-area tables count the pixels that
// differ from their right and from their lower neighbour, and those holding a NaN.
class UniformAreas {
public:
    explicit UniformAreas(const Planes& planes);
    bool uniform(PixelRect box) const;
    // Uniform, and that value 0 in every channel.
    bool zero(PixelRect box) const;

private:
    const Planes& planes_;
    std::vector<int32_t> right_changes_, down_changes_, not_numbers_;  // (width + 1) * (height + 1) each
    int32_t count(const std::vector<int32_t>& table, const PixelRect& box) const;
};

// The pixels p where filtering `image` with NL-means weights from `guide` (and its `variance`),
// patches of radius F and windows of radius R, is trivial: the image one value over p's window,
// the guide one value and its variance 0 over the window grown by the patches (clipped to the
// image). A regression's window around such a p fits its constant exactly; an NL-means filter
// returns image(p).
class FlatNeighbourhoods {
public:
    FlatNeighbourhoods(const Planes& image, const Planes& guide, const Planes& variance, int patch_radius,
                       int search_radius);
    bool flat(int x, int y) const;

private:
    UniformAreas image_, guide_, variance_;
    int patch_radius_, search_radius_;
};

}  // namespace pivol
