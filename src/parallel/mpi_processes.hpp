#pragma once
// The processes of an `mpirun` launch (Open MPI): MPI started on construction, finished on
// destruction. Only made when a command was launched on more than one process, so that a
// single run never starts MPI.
#include <mpi.h>

namespace buoy {

class MpiProcesses {
  public:
    // MPI with funnelled threads: OpenMP threads inside a process, messages from its main
    // thread only. Throws std::runtime_error when MPI cannot start.
    MpiProcesses(int* argc, char*** argv);
    ~MpiProcesses();
    MpiProcesses(const MpiProcesses&) = delete;
    MpiProcesses& operator=(const MpiProcesses&) = delete;

    int rank() const { return rank_; }
    int size() const { return size_; }
    // How many of them run on this machine (this one included), sharing its memory.
    int on_this_machine() const { return on_this_machine_; }
    MPI_Comm comm() const { return MPI_COMM_WORLD; }

  private:
    int rank_ = 0, size_ = 1, on_this_machine_ = 1;
};

}  // namespace buoy
