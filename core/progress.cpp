// Progress bar drawing.
#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace pivol {

Progress::Progress(int total_units, bool enabled)
    : m_total(total_units), m_enabled(enabled && isatty(STDERR_FILENO)), m_start(std::chrono::steady_clock::now()),
      m_last_draw(m_start) {}

void Progress::advance() {
    const int done = ++m_done;
    if (!m_enabled) return;
    std::unique_lock lock(m_draw_mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - m_last_draw < std::chrono::milliseconds(200) && done < m_total) return;
    m_last_draw = now;
    draw(done);
}

void Progress::draw(int done) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    const double frac = m_total > 0 ? double(done) / m_total : 1.0;
    const double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
    const int width = 30, filled = int(frac * width);
    char bar[width + 1];
    for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
    bar[width] = 0;
    std::fprintf(stderr, "\r[%s] %5.1f%%  %d/%d tiles  %.1fs elapsed  ETA %.1fs   ", bar, 100.0 * frac, done, m_total,
                 elapsed, eta);
    std::fflush(stderr);
}

void Progress::finish() {
    if (!m_enabled) return;
    std::lock_guard lock(m_draw_mutex);
    draw(m_done);
    std::fprintf(stderr, "\n");
}

}  // namespace pivol
