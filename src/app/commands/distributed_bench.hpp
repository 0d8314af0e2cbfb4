#pragma once
// `mpirun -np N buoy bench`: the bench's scene split over N processes (parallel/); rank 0
// reports the median steps/s and the partition's figures.
#include "app/commands/bench_command.hpp"
#include "app/commands/mpi_launch.hpp"

namespace buoy {

int distributed_bench_command(const BenchOptions& options, const MpiLaunch& launch, int* argc,
                              char*** argv);

}  // namespace buoy
