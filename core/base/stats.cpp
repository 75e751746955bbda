// Per-thread counter registry.
#include "core/base/stats.h"

#include <algorithm>
#include <mutex>
#include <vector>

namespace pivol {

namespace {
// Never destroyed: worker threads (oneTBB's, OpenVDB's) may exit after main() has returned and
// static destructors have run, and their counters still unregister here (found by ASan).
struct Registry {
    std::mutex mutex;
    std::vector<RenderCounters*> live;
    RenderCounters retired;
};
Registry& registry() {
    static Registry* r = new Registry;
    return *r;
}

struct Registration {
    RenderCounters counters;
    Registration() {
        Registry& r = registry();
        std::lock_guard lock(r.mutex);
        r.live.push_back(&counters);
    }
    ~Registration() {
        detail::t_thread_counters = nullptr;  // no pointer to the counters outlives them
        Registry& r = registry();
        std::lock_guard lock(r.mutex);
        r.retired += counters;
        r.live.erase(std::remove(r.live.begin(), r.live.end(), &counters), r.live.end());
    }
};
}  // namespace

namespace detail {
thread_local RenderCounters* t_thread_counters = nullptr;

RenderCounters& register_thread_counters() {
    thread_local Registration registration;
    t_thread_counters = &registration.counters;
    return registration.counters;
}
}  // namespace detail

RenderCounters total_counters() {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    RenderCounters sum = r.retired;
    for (const RenderCounters* c : r.live) sum += *c;
    return sum;
}

void reset_counters() {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    r.retired = {};
    for (RenderCounters* c : r.live) *c = {};
}

}  // namespace pivol
