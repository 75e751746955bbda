// A bound on work pivol cannot interrupt itself, such as OpenVDB reading a file: if the guarded
// scope has not ended after the given time, the process prints the message and exits with
// code 2 (bad input), instead of hanging. Never triggered by work that finishes in time.
#pragma once
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace pivol {

class Deadline {
public:
    Deadline(double seconds, std::string message);
    ~Deadline();
    Deadline(const Deadline&) = delete;
    Deadline& operator=(const Deadline&) = delete;

private:
    std::mutex m_mutex;
    std::condition_variable m_done_signal;
    bool m_done = false;
    std::thread m_watch;
};

}  // namespace pivol
