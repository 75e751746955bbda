// The render loop: fixed square tiles enumerated by index and distributed by oneTBB, every
// sample's random numbers derived from (seed, pixel, sample), so the image is bit-identical
// whatever the thread count. NaN, infinite and negative samples are counted and dropped.
#pragma once
#include <functional>

#include "core/camera.h"
#include "core/film.h"
#include "core/rng.h"

namespace pivol {

struct RenderOptions {
    int spp = 1;
    int tile_size = 16;
    uint64_t seed = 0;
    bool progress = true;
};

using RadianceFn = std::function<RGB(const Ray&, SampleStream&)>;

struct RenderResult {
    double seconds = 0.0;
    int threads = 0;
};

RenderResult render_image(const Camera& camera, const RadianceFn& radiance, const RenderOptions& options, Film& film);

}  // namespace pivol
