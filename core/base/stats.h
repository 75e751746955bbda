// Render counters, kept per thread (no atomics in hot loops) and summed at the end.
#pragma once
#include <cstdint>

namespace pivol {

struct RenderCounters {
    uint64_t rays = 0;            // boundary (Embree) queries, camera and shadow
    uint64_t point_queries = 0;   // nearest-surface (Embree) queries: SceneAccel::clearance
    uint64_t medium_lookups = 0;  // density / coefficient evaluations
    uint64_t camera_samples = 0;
    uint64_t discarded_samples = 0;  // NaN/Inf/negative radiance, never added to the film
    uint64_t path_cap_hits = 0;      // paths stopped by a safety cap on their vertex count
    uint64_t truncated_rays = 0;     // boundary queries cut short by the cap on crossings per ray

    RenderCounters& operator+=(const RenderCounters& o) {
        rays += o.rays;
        point_queries += o.point_queries;
        medium_lookups += o.medium_lookups;
        camera_samples += o.camera_samples;
        discarded_samples += o.discarded_samples;
        path_cap_hits += o.path_cap_hits;
        truncated_rays += o.truncated_rays;
        return *this;
    }
};

namespace detail {
// This thread's counters once registered (null before): a constant-initialised thread_local
// pointer, so that the hot paths' counting is one TLS load and an add, with no call and no
// initialisation guard (density lookups count every one).
extern thread_local RenderCounters* t_thread_counters;
RenderCounters& register_thread_counters();
}  // namespace detail

// This thread's counters.
inline RenderCounters& thread_counters() {
    RenderCounters* counters = detail::t_thread_counters;
    return counters ? *counters : detail::register_thread_counters();
}
// Sum over all threads, living and exited.
RenderCounters total_counters();
void reset_counters();

}  // namespace pivol
