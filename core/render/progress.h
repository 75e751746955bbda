// Progress of one whole render on stderr, every pass of a progressive render included:
// percent, samples per pixel reached, elapsed time and ETA, measured against the spp target or
// the time budget, whichever ends the run first. On a terminal it is one bar, redrawn at most
// 5 times a second; in a log or a pipe, where a redrawn bar would be a mess of carriage
// returns, it is a plain line every few seconds.
#pragma once
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>

namespace pivol {

struct ProgressGoal {
    int tiles = 1;             // per pass
    int spp_from = 0;          // samples per pixel held before the run (a resumed film's)
    int spp_to = 1;            // the target, or the cap with a time budget
    double time_budget = 0.0;  // seconds; 0: the run ends at spp_to
};

enum class ProgressStyle { none, bar, lines };
// none unless `enabled`; else a bar if stderr is a terminal, lines if not.
ProgressStyle stderr_progress_style(bool enabled);

class Progress {
public:
    static constexpr double k_line_seconds = 3.0;

    explicit Progress(const ProgressGoal& goal, ProgressStyle style, std::FILE* out = stderr,
                      double line_seconds = k_line_seconds);
    // A pass of the run that takes every pixel from spp_before to spp_after samples; called
    // between passes, never while tiles are running. With adaptive sampling only `tiles` of
    // them, holding `active_pixels` pixels, take the pass (-1: all).
    void begin_pass(int spp_before, int spp_after, int tiles = -1, long active_pixels = -1);
    void tile_done();              // thread-safe
    void finish(int spp_reached);  // the bar's last state and end of line

private:
    void draw(double elapsed, int tiles_done);
    double fraction(double elapsed, int tiles_done) const;

    ProgressGoal m_goal;
    ProgressStyle m_style;
    std::FILE* m_out;
    double m_interval;  // seconds between draws
    int m_pass_from = 0, m_pass_to = 0;
    int m_pass_tiles = 0;
    long m_active_pixels = -1;
    std::atomic<int> m_tiles_done{0};
    std::mutex m_draw_mutex;
    std::chrono::steady_clock::time_point m_start, m_last_draw;
};

}  // namespace pivol
