// Half-round-trip latency and bandwidth between ranks 0 and 1 (Open MPI), the figures the
// cost model of docs/parallel.md takes for the machine at hand:
//   mpirun -np 2 build/bench/buoy_mpi_pingpong
#include <chrono>
#include <cstdio>
#include <vector>

#include <mpi.h>

namespace {

// Seconds per one-way message of `bytes`: half the mean round trip over `repeats`.
double one_way_seconds(int rank, std::vector<char>& buffer, int bytes, int repeats) {
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < repeats; ++r) {
        if (rank == 0) {
            MPI_Send(buffer.data(), bytes, MPI_BYTE, 1, 0, MPI_COMM_WORLD);
            MPI_Recv(buffer.data(), bytes, MPI_BYTE, 1, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        } else if (rank == 1) {
            MPI_Recv(buffer.data(), bytes, MPI_BYTE, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            MPI_Send(buffer.data(), bytes, MPI_BYTE, 0, 0, MPI_COMM_WORLD);
        }
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s / (2.0 * repeats);
}

}  // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (size < 2) {
        if (rank == 0) std::fprintf(stderr, "buoy_mpi_pingpong: run it with mpirun -np 2\n");
        MPI_Finalize();
        return 2;
    }
    std::vector<char> buffer(size_t(16) << 20);
    one_way_seconds(rank, buffer, 8, 1000);  // warm-up
    const double latency = one_way_seconds(rank, buffer, 8, 20000);
    const int big = int(buffer.size());
    one_way_seconds(rank, buffer, big, 5);
    const double transfer = one_way_seconds(rank, buffer, big, 50);
    if (rank == 0)
        std::printf(
            "mpi pingpong: latency %.2f us (8 bytes, half a round trip); bandwidth "
            "%.2f GB/s (%d MB messages)\n",
            1e6 * latency, double(big) / transfer * 1e-9, big >> 20);
    MPI_Finalize();
    return 0;
}
