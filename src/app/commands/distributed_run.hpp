#pragma once
// `mpirun -np N buoy run SCENE`: the run over N processes (parallel/), each owning a region
// of the grid; rank 0 writes the frames (gathered), the summary and the messages.
#include "app/commands/mpi_launch.hpp"
#include "app/commands/run_command.hpp"

namespace buoy {

int distributed_run_command(const RunOptions& options, const MpiLaunch& launch, int* argc,
                            char*** argv);

}  // namespace buoy
