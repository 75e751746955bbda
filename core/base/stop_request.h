// A request to stop rendering (Ctrl-C, SIGTERM, or a test), and how long loops honour it. The
// render loop checks the flag between samples; a loop that can run for long inside one sample
// or during preparation (a march of a billion steps, a path of a million vertices, a tracking
// walk through a dense grid, a diffusion solve) calls poll_stop_request(), which throws
// StopRequested. The sample under way is then dropped, not added: the pixel's next sample index
// stays where it was, so a resumed render takes that sample again from its own random numbers
// and still equals an uninterrupted one.
#pragma once
#include <atomic>
#include <stdexcept>

namespace pivol {

class StopRequested : public std::runtime_error {
public:
    StopRequested() : std::runtime_error("interrupted") {}
};

// The one flag: the signal handlers (apps/interrupt.h) raise it; lock-free, so safe in them.
inline std::atomic<bool>& stop_request_flag() {
    static std::atomic<bool> flag{false};
    return flag;
}

inline bool stop_requested() { return stop_request_flag().load(std::memory_order_relaxed); }

inline void poll_stop_request() {
    if (stop_requested()) [[unlikely]]
        throw StopRequested();
}

}  // namespace pivol
