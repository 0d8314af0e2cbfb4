#include "app/commands/cpu_affinity.hpp"

#include <pthread.h>
#include <sched.h>

namespace buoy {

std::vector<int> allowed_cpus() {
    std::vector<int> cpus;
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return cpus;
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &allowed)) cpus.push_back(c);
    return cpus;
}

void pin_to(std::thread& t, const std::vector<int>& cpus, size_t k) {
    if (cpus.empty()) return;
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpus[k % cpus.size()], &set);
    pthread_setaffinity_np(t.native_handle(), sizeof set, &set);  // unpinned if refused
}

}  // namespace buoy
