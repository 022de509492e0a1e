#include "engine/memory_budget.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace ptcr {

namespace {
// A number from a cgroup v2 file ("max" or missing: none).
std::optional<uint64_t> read_cgroup(const char* path) {
    std::ifstream f(path);
    std::string s;
    if (!(f >> s) || s == "max") return std::nullopt;
    try {
        return static_cast<uint64_t>(std::stoull(s));
    } catch (...) {
        return std::nullopt;
    }
}
}  // namespace

uint64_t available_memory_bytes() {
    uint64_t avail = 0;
    std::ifstream f("/proc/meminfo");
    std::string line;
    while (std::getline(f, line)) {
        unsigned long long kb = 0;
        if (std::sscanf(line.c_str(), "MemAvailable: %llu kB", &kb) == 1) {
            avail = static_cast<uint64_t>(kb) * 1024;
            break;
        }
    }
    const auto limit = read_cgroup("/sys/fs/cgroup/memory.max");
    const auto used = read_cgroup("/sys/fs/cgroup/memory.current");
    if (limit && used && *limit > *used && (avail == 0 || *limit - *used < avail)) avail = *limit - *used;
    return avail;
}

std::string format_bytes(uint64_t bytes) {
    char buf[32];
    const double b = static_cast<double>(bytes);
    if (b >= 1024.0 * 1024 * 1024) std::snprintf(buf, sizeof buf, "%.1f GiB", b / (1024.0 * 1024 * 1024));
    else if (b >= 1024.0 * 1024) std::snprintf(buf, sizeof buf, "%.0f MiB", b / (1024.0 * 1024));
    else std::snprintf(buf, sizeof buf, "%.0f KiB", b / 1024.0);
    return buf;
}

std::optional<std::string> check_memory(uint64_t need, uint64_t budget, const std::string& what) {
    if (budget == 0) budget = available_memory_bytes();
    if (budget == 0 || need <= budget) return std::nullopt;
    return what + " needs about " + format_bytes(need) + " of memory; " + format_bytes(budget) +
           " is available: refused before allocating it";
}

}  // namespace ptcr
