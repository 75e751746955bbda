// Progress drawing.
#include "core/render/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstring>

namespace pivol {

ProgressStyle stderr_progress_style(bool enabled) {
    if (!enabled) return ProgressStyle::none;
    return isatty(STDERR_FILENO) ? ProgressStyle::bar : ProgressStyle::lines;
}

Progress::Progress(const ProgressGoal& goal, ProgressStyle style, std::FILE* out, double line_seconds)
    : m_goal(goal),
      m_style(style),
      m_out(out),
      m_interval(style == ProgressStyle::bar ? 0.2 : line_seconds),
      m_pass_from(goal.spp_from),
      m_pass_to(goal.spp_from),
      m_pass_tiles(goal.tiles),
      m_start(std::chrono::steady_clock::now()),
      m_last_draw(m_start) {}

void Progress::begin_pass(int spp_before, int spp_after, int tiles, long active_pixels) {
    m_pass_from = spp_before;
    m_pass_to = spp_after;
    m_pass_tiles = tiles >= 0 ? tiles : m_goal.tiles;
    m_active_pixels = active_pixels;
    m_tiles_done = 0;
}

void Progress::tile_done() {
    const int done = ++m_tiles_done;
    if (m_style == ProgressStyle::none) return;
    std::unique_lock lock(m_draw_mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - m_last_draw).count() < m_interval) return;
    m_last_draw = now;
    draw(std::chrono::duration<double>(now - m_start).count(), done);
}

// The larger of the share of samples taken and the share of the time budget spent: the run
// ends when either is complete.
double Progress::fraction(double elapsed, int tiles_done) const {
    const double pass_share = m_pass_tiles > 0 ? double(tiles_done) / m_pass_tiles : 1.0;
    const double spp_done = m_pass_from + (m_pass_to - m_pass_from) * pass_share;
    const int spp_total = m_goal.spp_to - m_goal.spp_from;
    double f = spp_total > 0 ? (spp_done - m_goal.spp_from) / spp_total : 1.0;
    if (m_goal.time_budget > 0.0) f = std::max(f, elapsed / m_goal.time_budget);
    return std::clamp(f, 0.0, 1.0);
}

void Progress::draw(double elapsed, int tiles_done) {
    const double f = fraction(elapsed, tiles_done);
    const double eta = f > 0.0 ? elapsed * (1.0 - f) / f : 0.0;
    const int reached = tiles_done >= m_pass_tiles ? m_pass_to : m_pass_from;  // every pixel holds these
    char spp[96], time[64];
    if (m_goal.time_budget > 0.0) {
        std::snprintf(spp, sizeof spp, "%d spp", reached);
        std::snprintf(time, sizeof time, "%.1f s of %g s", elapsed, m_goal.time_budget);
    } else {
        std::snprintf(spp, sizeof spp, "%d/%d spp", reached, m_goal.spp_to);
        std::snprintf(time, sizeof time, "%.1f s", elapsed);
    }
    if (m_active_pixels >= 0) {
        const size_t used = std::strlen(spp);
        std::snprintf(spp + used, sizeof spp - used, " (%ld pixels sampling)", m_active_pixels);
    }
    if (m_style == ProgressStyle::lines) {
        std::fprintf(m_out, "progress: %.0f%%, %s, %s, ETA %.1f s\n", 100.0 * f, spp, time, eta);
    } else {
        constexpr int k_width = 30;
        char bar[k_width + 1];
        for (int i = 0; i < k_width; ++i) bar[i] = i < int(f * k_width) ? '#' : '.';
        bar[k_width] = 0;
        std::fprintf(m_out, "\r[%s] %5.1f%%  %s  %s  ETA %.1f s   ", bar, 100.0 * f, spp, time, eta);
    }
    std::fflush(m_out);
}

void Progress::finish(int spp_reached) {
    if (m_style != ProgressStyle::bar) return;
    std::lock_guard lock(m_draw_mutex);
    m_pass_from = m_pass_to = spp_reached;
    draw(std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count(), 0);
    std::fprintf(m_out, "\n");
}

}  // namespace pivol
