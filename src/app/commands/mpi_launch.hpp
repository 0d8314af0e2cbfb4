#pragma once
// Whether this process was started by `mpirun` among several, read from the launcher's
// environment without starting MPI: a single run (no mpirun, or mpirun -np 1) never starts it.
namespace buoy {

struct MpiLaunch {
    int processes = 1;
    int rank = 0;
    bool split() const { return processes > 1; }
};

// Open MPI's OMPI_COMM_WORLD_SIZE and OMPI_COMM_WORLD_RANK, or the PMI_SIZE and PMI_RANK of
// other launchers (MPICH's Hydra, Slurm's srun).
MpiLaunch mpi_launch_from_environment();

}  // namespace buoy
