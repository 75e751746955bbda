// Per-thread counter registry.
#include "core/stats.h"

#include <algorithm>
#include <mutex>
#include <vector>

namespace pivol {

namespace {
std::mutex g_mutex;
std::vector<RenderCounters*> g_live;
RenderCounters g_retired;

struct Registration {
    RenderCounters counters;
    Registration() {
        std::lock_guard lock(g_mutex);
        g_live.push_back(&counters);
    }
    ~Registration() {
        std::lock_guard lock(g_mutex);
        g_retired += counters;
        g_live.erase(std::remove(g_live.begin(), g_live.end(), &counters), g_live.end());
    }
};
}  // namespace

RenderCounters& thread_counters() {
    thread_local Registration registration;
    return registration.counters;
}

RenderCounters total_counters() {
    std::lock_guard lock(g_mutex);
    RenderCounters sum = g_retired;
    for (const RenderCounters* c : g_live) sum += *c;
    return sum;
}

void reset_counters() {
    std::lock_guard lock(g_mutex);
    g_retired = {};
    for (RenderCounters* c : g_live) *c = {};
}

}  // namespace pivol
