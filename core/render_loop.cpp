// Tile scheduling with oneTBB.
#include "core/render_loop.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>

#include "core/progress.h"
#include "core/stats.h"

namespace pivol {

RenderResult render_image(const Camera& camera, const RadianceFn& radiance, const RenderOptions& opt, Film& film) {
    const int W = film.width(), H = film.height(), ts = opt.tile_size;
    const int tiles_x = (W + ts - 1) / ts, tiles_y = (H + ts - 1) / ts;
    const int n_tiles = tiles_x * tiles_y;
    const int threads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    Progress progress(n_tiles, opt.progress);
    const auto start = std::chrono::steady_clock::now();
    auto render_tile = [&](int tile) {
        const int x0 = (tile % tiles_x) * ts, y0 = (tile / tiles_x) * ts;
        RenderCounters& counters = thread_counters();
        for (int y = y0; y < std::min(y0 + ts, H); ++y)
            for (int x = x0; x < std::min(x0 + ts, W); ++x) {
                const uint64_t pixel = uint64_t(y) * W + x;
                for (int s = 0; s < opt.spp; ++s) {
                    SampleStream stream(opt.seed, pixel, uint64_t(s));
                    const Vec2 jitter = pixel_sample_offset(opt.seed, pixel, uint64_t(s));
                    const Ray ray = camera.generate_ray((x + jitter.x) / W, (y + jitter.y) / H);
                    const RGB L = radiance(ray, stream);
                    ++counters.camera_samples;
                    if (!L.is_finite() || L.min() < 0.0) {
                        ++counters.discarded_samples;
                        continue;
                    }
                    film.add_sample(x, y, L);
                }
            }
        progress.advance();
    };
    // Tiles are enumerated by index (not blocked_range2d, whose grain is only an upper bound)
    // so each tile has a fixed identity. The caller limits threads with tbb::global_control.
    tbb::parallel_for(0, n_tiles, 1, render_tile, tbb::simple_partitioner());
    progress.finish();
    return {std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), threads};
}

}  // namespace pivol
