#pragma once
// Placing the machine checks' threads (parallel_compute, cache_line_handoff): new threads
// tend to start on their creator's CPU, and the scheduler takes milliseconds to spread busy
// ones, longer than a check's trial. Pinned, each trial measures the CPUs it means to.
#include <thread>
#include <vector>

namespace buoy {

// The CPUs this process may run on, in order (empty where the system does not say).
std::vector<int> allowed_cpus();

// Pins `t` to the (k mod n)-th of `cpus` (n of them); nothing where the list is empty or the
// system refuses.
void pin_to(std::thread& t, const std::vector<int>& cpus, size_t k);

}  // namespace buoy
