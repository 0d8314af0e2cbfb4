#include "parallel/mpi_processes.hpp"

#include <stdexcept>

namespace buoy {

MpiProcesses::MpiProcesses(int* argc, char*** argv) {
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        throw std::runtime_error("MPI_Init_thread failed");
    // Errors come back as codes (and are thrown as exceptions here), not as MPI's abort.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    // The processes that share this one's memory: those of its machine.
    MPI_Comm node = MPI_COMM_NULL;
    if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node) ==
            MPI_SUCCESS &&
        node != MPI_COMM_NULL) {
        MPI_Comm_size(node, &on_this_machine_);
        MPI_Comm_free(&node);
    }
}

MpiProcesses::~MpiProcesses() {
    MPI_Finalize();
}

}  // namespace buoy
