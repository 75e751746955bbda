// Tile scheduling with oneTBB.
#include "core/render/render_loop.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/base/parallel.h"
#include "core/base/stats.h"
#include "core/base/stop_request.h"
#include "core/render/progress.h"

namespace pivol {

TileGrid::TileGrid(int width_, int height_, int size_)
    : width(width_),
      height(height_),
      size(size_),
      tiles_x((width_ + size_ - 1) / size_),
      tiles_y((height_ + size_ - 1) / size_) {}

void render_tile(const Camera& camera, const RadianceFn& radiance, const RenderOptions& opt, Film& film, int tile,
                 uint32_t target) {
    const TileGrid grid(film.width(), film.height(), opt.tile_size);
    const int W = film.width(), H = film.height();
    RenderCounters& counters = thread_counters();
    for (int y = grid.y0(tile); y < grid.y1(tile); ++y)
        for (int x = grid.x0(tile); x < grid.x1(tile); ++x) {
            const uint64_t pixel = uint64_t(y) * W + x;
            for (uint32_t s = film.taken(x, y); s < target; ++s) {
                if (opt.stop && opt.stop->load(std::memory_order_relaxed)) return;
                SampleStream stream(opt.seed, pixel, s);
                const Vec2 jitter = pixel_sample_offset(opt.seed, pixel, s);
                const Ray ray = camera.generate_ray((x + jitter.x) / W, (y + jitter.y) / H);
                RGB L;
                try {
                    L = radiance(ray, stream);
                } catch (const StopRequested&) {
                    return;  // the sample is dropped: taken again, from its own numbers, on resume
                }
                ++counters.camera_samples;
                if (!L.is_finite() || L.min() < 0.0) {
                    ++counters.discarded_samples;
                    film.discard_sample(x, y);
                    continue;
                }
                film.add_sample(x, y, L);
            }
        }
}

RenderResult render_image(const Camera& camera, const RadianceFn& radiance, const RenderOptions& opt, Film& film,
                          const PassCallback& after_pass) {
    const int n_tiles = TileGrid(film.width(), film.height(), opt.tile_size).count();
    RenderResult result;
    result.threads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    int pass_spp = opt.time_budget > 0.0 ? 1 : opt.spp;
    result.spp = int(film.min_taken());
    Progress progress({n_tiles, result.spp, opt.spp, opt.time_budget}, stderr_progress_style(opt.progress));
    while (result.spp < opt.spp) {
        const int n = std::min(pass_spp, opt.spp - result.spp);
        const double pass_start = elapsed();
        progress.begin_pass(result.spp, result.spp + n);
        // Tiles are enumerated by index (not blocked_range2d, whose grain is only an upper
        // bound) so each tile has a fixed identity. The caller limits threads (global_control).
        const uint32_t target = uint32_t(result.spp + n);
        auto render_here = [&](int tile) { render_tile(camera, radiance, opt, film, tile, target); };
        auto tile_done = [&] { progress.tile_done(); };
        if (opt.run_pass)
            opt.run_pass({n_tiles, target, render_here, tile_done});
        else
            parallel_for_index(0, n_tiles, [&](int tile) {
                render_here(tile);
                tile_done();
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
