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
// A pass's tiles are rendered on this process's threads, or handed out by `run_pass` (apps/mpi
// hands them to other processes and merges their pixels into the film).
// With a noise threshold, tiles whose pixels are all estimated below it stop taking samples at a
// pass's end (adaptive sampling, adaptive_sampling.h); such renders run on this process alone.
#pragma once
#include <algorithm>
#include <atomic>
#include <functional>

#include "core/base/function_ref.h"
#include "core/base/rng.h"
#include "core/base/scratch.h"
#include "core/base/tile_grid.h"
#include "core/image/film.h"
#include "core/scene/camera.h"

namespace pivol {

// The tiles of one pass: every pixel of every tile is to reach `target` samples. `render(tile)`
// renders a tile on this process into the film; `tile_done()` counts a finished tile (thread-safe).
struct PassTiles {
    int count;
    uint32_t target;
    FunctionRef<void(int)> render;
    FunctionRef<void()> tile_done;
};
// Returns when every tile has reached the target, or early when the stop flag is raised.
using PassRunner = std::function<void(const PassTiles&)>;

// The radiance along a camera ray from its stream of numbers, with the task's scratch (scratch.h).
using RadianceFn = std::function<RGB(const Ray&, SampleStream&, Scratch&)>;
// What a camera ray first meets, for a film with feature buffers (first_hit_features.h). It
// draws no random numbers, so the colour is the same with feature buffers as without.
using FeatureFn = std::function<PixelFeatures(const Ray&, Scratch&)>;

struct RenderOptions {
    int spp = 1;               // samples per pixel, or the cap with a time budget
    double time_budget = 0.0;  // seconds; 0: render all spp in one pass
    int tile_size = 16;
    uint64_t seed = 0;
    double noise_threshold = 0.0;  // > 0: adaptive sampling to this relative error

    bool progress = true;                     // one display for the whole run on stderr (core/render/progress.h)
    const std::atomic<bool>* stop = nullptr;  // raised: finish the current sample and return
    PassRunner run_pass;                      // empty: every tile on this process's threads
    FeatureFn features;                       // for a film with feature buffers
};

// Every pixel of `tile` takes its samples in order from its own next sample index up to
// `target`; returns early (the pixel being rendered keeps what it took) when options.stop rises.
// render_row does the same for pixels [x0, x1) of row y, with the caller's scratch.
void render_row(const Camera& camera, const RadianceFn& radiance, const RenderOptions& options, Film& film, int x0,
                int x1, int y, uint32_t target, Scratch& scratch);
void render_tile(const Camera& camera, const RadianceFn& radiance, const RenderOptions& options, Film& film, int tile,
                 uint32_t target);

struct RenderResult;
// Called after every pass with the progress so far (e.g. to write snapshots).
using PassCallback = std::function<void(const RenderResult&)>;

struct RenderResult {
    double seconds = 0.0;
    double last_pass_seconds = 0.0;
    int spp = 0;  // samples every pixel holds (a resumed film's included)
    // With adaptive sampling, the most any pixel holds and the mean over the pixels (else spp).
    int max_spp = 0;
    double mean_spp = 0.0;
    int passes = 0;
    int threads = 0;
    bool interrupted = false;  // stopped early: pixels may hold different sample counts
};

RenderResult render_image(const Camera& camera, const RadianceFn& radiance, const RenderOptions& options, Film& film,
                          const PassCallback& after_pass = {});

}  // namespace pivol
