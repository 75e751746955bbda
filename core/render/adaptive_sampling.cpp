// Which blocks of pixels keep sampling; see adaptive_sampling.h.
#include "core/render/adaptive_sampling.h"

#include <algorithm>
#include <cmath>

namespace pivol {

double pixel_relative_error(const Film& film, int x, int y) {
    const RGB mean = film.mean(x, y), variance = film.variance_of_mean(x, y);
    const double sum = mean.r + mean.g + mean.b;
    const double error = std::sqrt(variance.r + variance.g + variance.b);
    return sum > 0.0 ? error / sum : (error > 0.0 ? k_infinity : 0.0);
}

uint32_t next_sample_target(uint32_t target, uint32_t cap) {
    return std::min(cap, target == 0 ? 1u : target + std::min(target, 64u));
}

std::vector<int> adaptive_pass_blocks(const Film& film, const TileGrid& blocks, uint32_t previous, uint32_t target,
                                      double threshold) {
    // Whether every pixel of the block is below the threshold.
    const auto converged = [&](int block) {
        for (int y = blocks.y0(block); y < blocks.y1(block); ++y)
            for (int x = blocks.x0(block); x < blocks.x1(block); ++x)
                if (!(pixel_relative_error(film, x, y) < threshold)) return false;
        return true;
    };
    std::vector<int> active;
    for (int block = 0; block < blocks.count(); ++block) {
        uint32_t lo = UINT32_MAX, hi = 0;
        for (int y = blocks.y0(block); y < blocks.y1(block); ++y)
            for (int x = blocks.x0(block); x < blocks.x1(block); ++x) {
                lo = std::min(lo, film.taken(x, y));
                hi = std::max(hi, film.taken(x, y));
            }
        if (hi < previous || lo >= target) continue;  // stopped at an earlier pass, or done with this one
        if (lo == previous && hi == previous && previous >= k_adaptive_min_spp && converged(block)) continue;
        active.push_back(block);
    }
    return active;
}

}  // namespace pivol
