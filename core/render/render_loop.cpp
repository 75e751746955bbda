// Tile scheduling with oneTBB.
#include "core/render/render_loop.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/base/parallel.h"
#include "core/base/stats.h"
#include "core/base/stop_request.h"
#include "core/render/adaptive_sampling.h"
#include "core/render/progress.h"

namespace pivol {

void render_row(const Camera& camera, const RadianceFn& radiance, const RenderOptions& opt, Film& film, int x0, int x1,
                int y, uint32_t target, Scratch& scratch) {
    const int W = film.width(), H = film.height();
    RenderCounters& counters = thread_counters();
    for (int x = x0; x < x1; ++x) {
        const uint64_t pixel = uint64_t(y) * W + x;
        for (uint32_t s = film.taken(x, y); s < target; ++s) {
            if (opt.stop && opt.stop->load(std::memory_order_relaxed)) return;
            SampleStream stream(opt.seed, pixel, s);
            const Vec2 jitter = pixel_sample_offset(opt.seed, pixel, s);
            const Ray ray = camera.generate_ray((x + jitter.x) / W, (y + jitter.y) / H);
            RGB L;
            try {
                L = radiance(ray, stream, scratch);
            } catch (const StopRequested&) {
                return;  // the sample is dropped: taken again, from its own numbers, on resume
            }
            ++counters.camera_samples;
            if (!L.is_finite() || L.min() < 0.0) {
                ++counters.discarded_samples;
                film.discard_sample(x, y);
                continue;
            }
            if (film.has_features())
                film.add_sample(x, y, L, opt.features(ray, scratch));
            else
                film.add_sample(x, y, L);
        }
    }
}

void render_tile(const Camera& camera, const RadianceFn& radiance, const RenderOptions& opt, Film& film, int tile,
                 uint32_t target) {
    const TileGrid grid(film.width(), film.height(), opt.tile_size);
    Scratch scratch;
    for (int y = grid.y0(tile); y < grid.y1(tile); ++y) {
        if (opt.stop && opt.stop->load(std::memory_order_relaxed)) return;
        render_row(camera, radiance, opt, film, grid.x0(tile), grid.x1(tile), y, target, scratch);
    }
}

namespace {

double mean_taken(const Film& film) {
    double sum = 0.0;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) sum += film.taken(x, y);
    return sum / (double(film.width()) * film.height());
}

// Passes of the progressive sequence of targets, each over the blocks still above the threshold
// (adaptive_sampling.h), until none is or the cap or the time budget is reached; a resumed film
// starts in the pass its samples reached.
RenderResult render_adaptive(const Camera& camera, const RadianceFn& radiance, const RenderOptions& opt, Film& film,
                             const PassCallback& after_pass) {
    const TileGrid blocks(film.width(), film.height(), k_adaptive_block);
    RenderResult result;
    result.threads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    const uint32_t cap = uint32_t(opt.spp);
    uint32_t previous = 0, target = next_sample_target(0, cap);
    while (target < film.max_taken()) previous = std::exchange(target, next_sample_target(target, cap));
    Progress progress({blocks.count(), int(film.min_taken()), opt.spp, opt.time_budget},
                      stderr_progress_style(opt.progress));
    auto finish = [&](bool interrupted) {
        result.spp = int(film.min_taken());
        result.max_spp = int(film.max_taken());
        result.mean_spp = mean_taken(film);
        result.interrupted = interrupted;
        result.seconds = elapsed();
        progress.finish(result.spp);
        return result;
    };
    for (;;) {
        const std::vector<int> active = adaptive_pass_blocks(film, blocks, previous, target, opt.noise_threshold);
        if (!active.empty()) {
            const double pass_start = elapsed();
            // A block's rows are the work items (the film's tiles play no part): the blocks still
            // above the threshold are scattered, and rows keep every thread busy to the end.
            std::vector<std::pair<int, int>> rows;  // (block, y)
            long active_pixels = 0;
            for (int block : active)
                for (int y = blocks.y0(block); y < blocks.y1(block); ++y) {
                    rows.emplace_back(block, y);
                    active_pixels += blocks.x1(block) - blocks.x0(block);
                }
            progress.begin_pass(int(previous), int(target), int(rows.size()), active_pixels);
            parallel_for_index(0, int(rows.size()), [&](int i) {
                const auto [block, y] = rows[i];
                Scratch scratch;
                render_row(camera, radiance, opt, film, blocks.x0(block), blocks.x1(block), y, target, scratch);
                progress.tile_done();
            });
            if (opt.stop && opt.stop->load()) return finish(true);
            ++result.passes;
            result.last_pass_seconds = elapsed() - pass_start;
            result.spp = int(film.min_taken());
            result.seconds = elapsed();
            if (after_pass) after_pass(result);
        }
        // No block reached this pass's target: every one has stopped.
        if (film.max_taken() < target || target >= cap) break;
        if (opt.time_budget > 0.0 && elapsed() >= opt.time_budget) break;
        previous = std::exchange(target, next_sample_target(target, cap));
    }
    return finish(false);
}

}  // namespace

RenderResult render_image(const Camera& camera, const RadianceFn& radiance, const RenderOptions& opt, Film& film,
                          const PassCallback& after_pass) {
    if (opt.noise_threshold > 0.0) {
        if (opt.run_pass) throw std::invalid_argument("adaptive sampling renders on one process only");
        return render_adaptive(camera, radiance, opt, film, after_pass);
    }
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
    result.max_spp = result.spp;
    result.mean_spp = result.spp;
    return result;
}

}  // namespace pivol
