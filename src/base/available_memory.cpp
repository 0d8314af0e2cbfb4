#include "base/available_memory.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace buoy {
namespace {

namespace fs = std::filesystem;

// A file's first value as bytes; nothing for "max" (no limit), a missing file or text.
std::optional<double> read_bytes(const fs::path& file) {
    std::ifstream in(file);
    double value = 0.0;
    if (!(in >> value)) return std::nullopt;
    return value;
}

// The value of `key` in a "key value" file such as memory.stat.
double stat_value(const fs::path& file, const std::string& key) {
    std::ifstream in(file);
    std::string k;
    double value = 0.0;
    while (in >> k >> value)
        if (k == key) return value;
    return 0.0;
}

// What a group and the groups above it leave under their limits, walking up from `group` to
// `top` (the hierarchy's root, which has no limit file).
std::optional<double> room_in_groups(fs::path group, const fs::path& top, const char* limit_file,
                                     const char* usage_file, const char* inactive_key) {
    // Limits at or beyond 2^62 are the kernel's "unlimited" of cgroup v1.
    constexpr double kUnlimited = 4.0e18;
    std::optional<double> room;
    for (int level = 0; level < 64; ++level) {
        const std::optional<double> limit = read_bytes(group / limit_file);
        if (limit && *limit < kUnlimited) {
            const double used = read_bytes(group / usage_file).value_or(0.0) -
                                stat_value(group / "memory.stat", inactive_key);
            const double left = std::max(0.0, *limit - std::max(0.0, used));
            room = room ? std::min(*room, left) : left;
        }
        if (group == top || group == group.parent_path()) break;
        group = group.parent_path();
    }
    return room;
}

std::optional<double> lower(std::optional<double> a, std::optional<double> b) {
    if (a && b) return std::min(*a, *b);
    return a ? a : b;
}

}  // namespace

std::optional<double> available_memory_under(const std::string& root) {
    std::optional<double> available;
    {
        std::ifstream meminfo(root + "/proc/meminfo");
        std::string key, unit;
        double kb = 0.0;
        while (meminfo >> key >> kb >> unit)
            if (key == "MemAvailable:") available = kb * 1024.0;
    }
    // /proc/self/cgroup: "0::/path" for v2, "4:memory:/path" for v1's memory controller.
    std::ifstream groups(root + "/proc/self/cgroup");
    std::string line;
    const fs::path sys = fs::path(root + "/sys/fs/cgroup");
    while (std::getline(groups, line)) {
        const size_t a = line.find(':'), b = line.find(':', a + 1);
        if (a == std::string::npos || b == std::string::npos) continue;
        const std::string controllers = line.substr(a + 1, b - a - 1);
        const std::string path = line.substr(b + 1);
        const fs::path relative = fs::path(path).relative_path();
        if (controllers.empty()) {
            const fs::path group = relative.empty() ? sys : sys / relative;
            available = lower(available, room_in_groups(group, sys, "memory.max", "memory.current",
                                                        "inactive_file"));
            continue;
        }
        std::stringstream list(controllers);
        std::string controller;
        bool memory = false;
        while (std::getline(list, controller, ',')) memory = memory || controller == "memory";
        if (!memory) continue;
        // Inside a container the group's path is often not under the mount: its own group
        // is the mount's root.
        const fs::path top = sys / "memory";
        std::error_code ec;
        const fs::path group =
            !relative.empty() && fs::is_directory(top / relative, ec) ? top / relative : top;
        available =
            lower(available, room_in_groups(group, top, "memory.limit_in_bytes",
                                            "memory.usage_in_bytes", "total_inactive_file"));
    }
    return available;
}

}  // namespace buoy
