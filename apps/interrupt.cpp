// Signal handlers that raise the stop request (an atomic flag, lock-free, so safe in a handler).
#include "apps/interrupt.h"

#include <csignal>

#include "core/base/stop_request.h"

namespace pivol {

namespace {
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_signal(int) { stop_request_flag().store(true, std::memory_order_relaxed); }
}  // namespace

void install_interrupt_handlers() {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
}

}  // namespace pivol
