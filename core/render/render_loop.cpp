// Tile scheduling with oneTBB.
#include "core/render/render_loop.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/base/parallel.h"
#include "core/base/stats.h"
#include "core/render/progress.h"

namespace pivol {

RenderResult render_image(const Camera& camera, const RadianceFn& radiance, const RenderOptions& opt, Film& film,
                          const PassCallback& after_pass) {
    const int W = film.width(), H = film.height(), ts = opt.tile_size;
    const int tiles_x = (W + ts - 1) / ts, tiles_y = (H + ts - 1) / ts;
    const int n_tiles = tiles_x * tiles_y;
    RenderResult result;
    result.threads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    // Every pixel takes its samples in order up to `target`, from wherever it stands (a resumed
    // film's pixels may stand at different sample indices).
    auto render_tile = [&](int tile, uint32_t target) {
        const int x0 = (tile % tiles_x) * ts, y0 = (tile / tiles_x) * ts;
        RenderCounters& counters = thread_counters();
        for (int y = y0; y < std::min(y0 + ts, H); ++y)
            for (int x = x0; x < std::min(x0 + ts, W); ++x) {
                const uint64_t pixel = uint64_t(y) * W + x;
                for (uint32_t s = film.taken(x, y); s < target; ++s) {
                    if (opt.stop && opt.stop->load(std::memory_order_relaxed)) return;
                    SampleStream stream(opt.seed, pixel, s);
                    const Vec2 jitter = pixel_sample_offset(opt.seed, pixel, s);
                    const Ray ray = camera.generate_ray((x + jitter.x) / W, (y + jitter.y) / H);
                    const RGB L = radiance(ray, stream);
                    ++counters.camera_samples;
                    if (!L.is_finite() || L.min() < 0.0) {
                        ++counters.discarded_samples;
                        film.discard_sample(x, y);
                        continue;
                    }
                    film.add_sample(x, y, L);
                }
            }
    };
    int pass_spp = opt.time_budget > 0.0 ? 1 : opt.spp;
    result.spp = int(film.min_taken());
    Progress progress({n_tiles, result.spp, opt.spp, opt.time_budget}, stderr_progress_style(opt.progress));
    while (result.spp < opt.spp) {
        const int n = std::min(pass_spp, opt.spp - result.spp);
        const double pass_start = elapsed();
        progress.begin_pass(result.spp, result.spp + n);
        // Tiles are enumerated by index (not blocked_range2d, whose grain is only an upper
        // bound) so each tile has a fixed identity. The caller limits threads (global_control).
        parallel_for_index(0, n_tiles, [&](int tile) {
            render_tile(tile, uint32_t(result.spp + n));
            progress.tile_done();
        });
        if (opt.stop && opt.stop->load()) {
            progress.finish(result.spp);
            result.interrupted = true;
            result.seconds = elapsed();
            return result;
        }
        result.spp += n;
        ++result.passes;
        result.last_pass_seconds = elapsed() - pass_start;
        result.seconds = elapsed();
        if (after_pass) after_pass(result);
        if (opt.time_budget > 0.0 && elapsed() >= opt.time_budget) break;
        if (result.passes > 1) pass_spp = std::min(2 * pass_spp, 64);
        // A pass ends where the budget would: no bigger than the time left, at the pace of the
        // pass just finished (so a slow scene does not overshoot by a whole 64-spp pass).
        if (opt.time_budget > 0.0) {
            const double per_spp = result.last_pass_seconds / n, left = opt.time_budget - elapsed();
            pass_spp = int(std::clamp(std::ceil(left / std::max(per_spp, 1e-12)), 1.0, double(pass_spp)));
        }
    }
    progress.finish(result.spp);
    result.seconds = elapsed();
    return result;
}

}  // namespace pivol
