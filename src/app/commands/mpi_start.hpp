#pragma once
// Starting MPI for a command launched on several processes (mpi_launch.hpp), shared by the
// split run and the split bench.
#include <optional>

#include "app/commands/mpi_launch.hpp"

#ifdef BUOY_WITH_MPI
#include "parallel/mpi_processes.hpp"
#endif

namespace buoy {

// Rank 0 says that this buoy was built without MPI; the exit status of bad input.
int report_built_without_mpi(const MpiLaunch& launch);

#ifdef BUOY_WITH_MPI
// Starts MPI into `processes`; false after rank 0 has said why it could not.
bool start_mpi_or_report(const MpiLaunch& launch, int* argc, char*** argv,
                         std::optional<MpiProcesses>& processes);
#endif

}  // namespace buoy
