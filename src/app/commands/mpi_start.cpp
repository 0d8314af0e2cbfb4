#include "app/commands/mpi_start.hpp"

#include <cstdio>
#include <stdexcept>

#include "app/commands/run_command.hpp"

namespace buoy {

int report_built_without_mpi(const MpiLaunch& launch) {
    if (launch.rank == 0)
        std::fprintf(stderr,
                     "buoy: launched on %d processes, but this buoy was built without MPI "
                     "(BUOY_WITH_MPI=OFF): run it without mpirun, or rebuild with MPI\n",
                     launch.processes);
    return kExitBadInput;
}

#ifdef BUOY_WITH_MPI
bool start_mpi_or_report(const MpiLaunch& launch, int* argc, char*** argv,
                         std::optional<MpiProcesses>& processes) {
    try {
        processes.emplace(argc, argv);
        return true;
    } catch (const std::runtime_error& e) {
        if (launch.rank == 0) std::fprintf(stderr, "buoy: %s\n", e.what());
        return false;
    }
}
#endif

}  // namespace buoy
