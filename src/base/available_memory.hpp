#pragma once
#include <optional>
#include <string>

namespace buoy {

// The memory a new run can count on, read under `root` ("" for this machine; the tests give a
// folder laid out like one): the lower of the kernel's estimate (MemAvailable in
// /proc/meminfo) and, for each control group the process is in and each group above it, its
// limit less what it uses, not counting the page cache it can drop (cgroup v2: memory.max,
// memory.current and memory.stat's inactive_file; v1: memory.limit_in_bytes,
// memory.usage_in_bytes and total_inactive_file). Nothing when none of these can be read.
std::optional<double> available_memory_under(const std::string& root);

}  // namespace buoy
