// The watch thread of a Deadline.
#include "core/base/deadline.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace pivol {

Deadline::Deadline(double seconds, std::string message)
    : m_watch([this, seconds, message = std::move(message)] {
          std::unique_lock<std::mutex> lock(m_mutex);
          if (m_done_signal.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return m_done; })) return;
          std::fprintf(stderr, "pivol: error: %s\n", message.c_str());
          std::fflush(stderr);
          std::_Exit(2);  // the stuck thread cannot be stopped; nothing half-written is renamed
      }) {}

Deadline::~Deadline() {
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        m_done = true;
    }
    m_done_signal.notify_one();
    m_watch.join();
}

}  // namespace pivol
