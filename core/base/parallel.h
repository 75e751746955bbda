// The one parallel loop pivol uses: body(i) for every i in [begin, end), one oneTBB task per
// index (simple_partitioner, grain 1, so an index is a fixed unit of work such as a tile).
//
// Under ThreadSanitizer (`make check-thread`) the same loop runs on plain std::threads that
// take indices from an atomic counter, as many as oneTBB would use. Debian's oneTBB is not
// built with the sanitizer, so the hand-over of work between its threads is invisible to it
// and would be reported as races everywhere; with std::threads every synchronisation is
// visible, and what the sanitizer reports is a race in pivol's own code.
#pragma once
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#if defined(__SANITIZE_THREAD__)
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>
#endif

namespace pivol {

template <typename Body>
void parallel_for_index(int begin, int end, const Body& body) {
#if defined(__SANITIZE_THREAD__)
    const size_t n_threads = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    std::atomic<int> next{begin};
    std::mutex failure_mutex;
    std::exception_ptr failure;  // the first exception a body threw, rethrown here as oneTBB does
    std::vector<std::thread> workers;
    for (size_t t = 0; t < n_threads; ++t)
        workers.emplace_back([&] {
            try {
                for (int i = next++; i < end; i = next++) body(i);
            } catch (...) {
                next = end;
                const std::lock_guard<std::mutex> lock(failure_mutex);
                if (!failure) failure = std::current_exception();
            }
        });
    for (std::thread& w : workers) w.join();
    if (failure) std::rethrow_exception(failure);
#else
    tbb::parallel_for(begin, end, 1, body, tbb::simple_partitioner());
#endif
}

}  // namespace pivol
