#include "app/commands/mpi_launch.hpp"

#include <cstdlib>

namespace buoy {
namespace {

int environment_int(const char* name, const char* fallback, int otherwise) {
    const char* text = std::getenv(name);
    if (!text) text = std::getenv(fallback);
    if (!text) return otherwise;
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    return end != text && *end == '\0' && v >= 0 && v < (1L << 24) ? int(v) : otherwise;
}

}  // namespace

MpiLaunch mpi_launch_from_environment() {
    MpiLaunch launch;
    launch.processes = environment_int("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", 1);
    launch.rank = environment_int("OMPI_COMM_WORLD_RANK", "PMI_RANK", 0);
    if (launch.processes < 1) launch.processes = 1;
    return launch;
}

}  // namespace buoy
