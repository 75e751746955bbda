// Memory figures from /proc (Linux): MemAvailable, the cgroup v2 limit and the resident set.
#include "core/base/memory_budget.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>

#include "core/base/error.h"

namespace pivol {

namespace {

std::atomic<uint64_t> g_limit{0};
constexpr uint64_t k_unknown = std::numeric_limits<uint64_t>::max();

uint64_t meminfo_available() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    uint64_t kib = 0;
    std::string unit;
    while (in >> key >> kib >> unit)
        if (key == "MemAvailable:") return kib * 1024;
    return k_unknown;
}

// The first number in a one-line file ("max" and missing files are unknown).
uint64_t read_number(const char* path) {
    std::ifstream in(path);
    uint64_t value = 0;
    return in >> value ? value : k_unknown;
}

uint64_t cgroup_available() {
    const uint64_t limit = read_number("/sys/fs/cgroup/memory.max");
    const uint64_t used = read_number("/sys/fs/cgroup/memory.current");
    if (limit == k_unknown || used == k_unknown) return k_unknown;
    return limit > used ? limit - used : 0;
}

uint64_t resident_bytes() {
    std::ifstream in("/proc/self/statm");
    uint64_t size = 0, resident = 0;
    if (!(in >> size >> resident)) return 0;
    return resident * uint64_t(sysconf(_SC_PAGESIZE));
}

}  // namespace

void set_memory_limit(uint64_t bytes) { g_limit = bytes; }

uint64_t memory_available() {
    uint64_t available = std::min(meminfo_available(), cgroup_available());
    if (const uint64_t cap = g_limit.load()) {
        const uint64_t held = resident_bytes();
        available = std::min(available, cap > held ? cap - held : 0);
    }
    return available;
}

std::optional<std::string> memory_shortfall(uint64_t bytes) {
    const uint64_t available = memory_available();
    if (bytes <= available) return std::nullopt;
    const bool capped = g_limit.load() != 0;
    return "needs " + human_bytes(bytes) + ", but only " + human_bytes(available) + " " +
           (capped ? "remain under --max-memory " + human_bytes(g_limit.load()) : "are available on this machine") +
           "; make it smaller" + (capped ? " or raise --max-memory" : "");
}

void check_memory(const std::string& what, uint64_t bytes) {
    if (const auto why = memory_shortfall(bytes)) throw InputError("", "", what + " " + *why);
}

std::optional<uint64_t> parse_byte_size(const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || !(value > 0.0)) return std::nullopt;
    std::string unit(end);
    for (char& c : unit) c = char(std::toupper(static_cast<unsigned char>(c)));
    for (const char* suffix : {"IB", "B"})
        if (unit.size() > std::strlen(suffix) && unit.ends_with(suffix)) unit.resize(unit.size() - std::strlen(suffix));
    static const std::string units = "KMGT";
    double scale = 1.0;
    if (!unit.empty()) {
        const size_t power = units.find(unit[0]);
        if (unit.size() != 1 || power == std::string::npos) return std::nullopt;
        scale = std::pow(1024.0, double(power + 1));
    }
    const double bytes = value * scale;
    if (!(bytes < 1.8e19)) return std::nullopt;
    return uint64_t(bytes);
}

std::string human_bytes(uint64_t bytes) {
    static const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double value = double(bytes);
    int unit = 0;
    while (value >= 1024.0 && unit < 6) {
        value /= 1024.0;
        ++unit;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, unit == 0 ? "%.0f %s" : "%.1f %s", value, units[unit]);
    return buf;
}

}  // namespace pivol
