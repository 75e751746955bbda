// Rendering beside MPI: each rank's main thread talks MPI (MPI_THREAD_FUNNELED) and polls for
// messages while this thread renders with oneTBB, so that a rank can hand out work or hear
// "stop" in the middle of a unit. Its exception, if any, comes back from join().
#pragma once
#include <atomic>
#include <exception>
#include <thread>
#include <utility>

namespace pivol {

class RenderThread {
public:
    template <typename Body>
    explicit RenderThread(Body body)
        : m_thread([this, body = std::move(body)] {
              try {
                  body();
              } catch (...) {
                  m_error = std::current_exception();
              }
              m_finished.store(true, std::memory_order_release);
          }) {}
    RenderThread(const RenderThread&) = delete;
    ~RenderThread() {
        if (m_thread.joinable()) m_thread.join();
    }
    bool finished() const { return m_finished.load(std::memory_order_acquire); }
    // Waits for the body and rethrows what it threw.
    void join() {
        m_thread.join();
        if (m_error) std::rethrow_exception(m_error);
    }

private:
    std::atomic<bool> m_finished{false};
    std::exception_ptr m_error;
    std::thread m_thread;  // last: it starts once the members it writes exist
};

}  // namespace pivol
