// Adaptive sampling (`film.noise_threshold`, `--noise-threshold`): a block of 4 x 4 pixels stops
// taking samples once every pixel of it holds a relative error, estimated from its own samples,
// below the threshold. The render then runs in passes of a fixed sequence of sample targets
// (1, 2, 4, ..., 64, then 64 more each pass: the progressive sequence), and each decision is taken
// at a pass's end from the block's pixels alone. So every decision is a function of the film's
// state: the same for any thread count, and a resumed render retakes it exactly, finding from
// each block's sample counts whether it stopped earlier, waits for the current pass, or was
// half-way through it.
//
// Decided per block, not per pixel: a pixel's decision read from its neighbours would change as
// they take the samples of an interrupted pass, and one pixel's estimate at 16 samples can be
// lucky; the worst of sixteen rarely is. Blocks of 16 x 16 (the film's tiles) stop far later:
// one noisy pixel keeps 255 others sampling (BENCHMARKS.md, "Adaptive sampling"). Stopping on an
// estimate made from the samples themselves is biased in principle (a block stops sooner where
// its samples happen to agree); docs/command-line.md says by how much.
#pragma once
#include <cstdint>
#include <vector>

#include "core/image/film.h"
#include "core/render/render_loop.h"

namespace pivol {

// The side of the blocks of pixels that stop together.
constexpr int k_adaptive_block = 4;
// Samples every pixel takes before its block may stop: fewer give too rough a variance estimate.
constexpr uint32_t k_adaptive_min_spp = 16;

// The standard error of a pixel's mean over the mean, summed over the channels (0 for a pixel
// that has seen no light).
double pixel_relative_error(const Film& film, int x, int y);

// The next sample target of the progressive sequence after `target` (0 for the first), at most `cap`.
uint32_t next_sample_target(uint32_t target, uint32_t cap);

// The blocks (of `blocks`) to render in the pass from `previous` to `target` samples: those
// half-way through it, and those that all reached `previous` and are still above the threshold
// (or below the minimum samples); not those that stopped at an earlier pass's end or already
// hold `target`.
std::vector<int> adaptive_pass_blocks(const Film& film, const TileGrid& blocks, uint32_t previous, uint32_t target,
                                      double threshold);

}  // namespace pivol
