// Progress bar on stderr: percent, tiles, elapsed time and ETA, redrawn at most 5 times a
// second. Quiet when stderr is not a terminal or when asked.
#pragma once
#include <atomic>
#include <chrono>
#include <mutex>

namespace pivol {

class Progress {
public:
    Progress(int total_units, bool enabled);
    void advance();  // thread-safe
    void finish();

private:
    void draw(int done);
    int m_total;
    bool m_enabled;
    std::atomic<int> m_done{0};
    std::mutex m_draw_mutex;
    std::chrono::steady_clock::time_point m_start, m_last_draw;
};

}  // namespace pivol
