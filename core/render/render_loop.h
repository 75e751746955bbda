// The render loop: fixed square tiles enumerated by index and distributed by oneTBB, every
// sample's random numbers derived from (seed, pixel, sample), so the image is bit-identical
// whatever the thread count. NaN, infinite and negative samples are counted and dropped.
// With a time budget it renders progressively, in passes of 1, 1, 2, 4, ... 64 samples per
// pixel over the whole image (a pass never planned to outlast the time left, at the pace of
// the previous one), and stops after the pass during which the budget ran out;
// samples are added in the same order as in one pass, so N samples rendered progressively
// give the same image, bit for bit, as N samples rendered at once. A film that already holds
// samples (a resumed render) continues each pixel from its own next sample index, so an
// interrupted and resumed render equals an uninterrupted one bit for bit.
#pragma once
#include <atomic>
#include <functional>

#include "core/base/rng.h"
#include "core/image/film.h"
#include "core/scene/camera.h"

namespace pivol {

struct RenderOptions {
    int spp = 1;               // samples per pixel, or the cap with a time budget
    double time_budget = 0.0;  // seconds; 0: render all spp in one pass
    int tile_size = 16;
    uint64_t seed = 0;
    bool progress = true;                     // one display for the whole run on stderr (core/render/progress.h)
    const std::atomic<bool>* stop = nullptr;  // raised: finish the current sample and return
};

using RadianceFn = std::function<RGB(const Ray&, SampleStream&)>;

struct RenderResult;
// Called after every pass with the progress so far (e.g. to write snapshots).
using PassCallback = std::function<void(const RenderResult&)>;

struct RenderResult {
    double seconds = 0.0;
    double last_pass_seconds = 0.0;
    int spp = 0;  // samples every pixel holds (a resumed film's included)
    int passes = 0;
    int threads = 0;
    bool interrupted = false;  // stopped early: pixels may hold different sample counts
};

RenderResult render_image(const Camera& camera, const RadianceFn& radiance, const RenderOptions& options, Film& film,
                          const PassCallback& after_pass = {});

}  // namespace pivol
