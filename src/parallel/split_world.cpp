#include "buoy/parallel.hpp"

#include "parallel/halo_exchange.hpp"
#include "sim/simulation.hpp"

namespace buoy {

struct SplitWorld::Exchange {
    Exchange(MPI_Comm c, float support_radius, const ExchangeOptions& options)
        : halo(c, support_radius, options), comm(c) {}
    HaloExchange halo;
    MPI_Comm comm;
};

SplitWorld::SplitWorld(World& world, MPI_Comm comm) : world_(world) {
    // A world made as a part (WorldOptions::part, parts) belongs to a split over as many
    // processes, as the process of that rank; every process refuses alike if one does not.
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const WorldOptions& made = world.options();
    const int fits = made.parts == 1 || (made.parts == size && made.part == rank) ? 1 : 0;
    int all_fit = 0;
    MPI_Allreduce(&fits, &all_fit, 1, MPI_INT, MPI_MIN, comm);
    if (!all_fit)
        throw SceneError("SplitWorld: a world made as part " + std::to_string(made.part) + " of " +
                         std::to_string(made.parts) + " split over " + std::to_string(size) +
                         " processes (rank " + std::to_string(rank) +
                         "; every process's world must be part <rank> of <processes>, or whole)");
    Simulation& sim = world.simulation();
    const ParallelDef& p = sim.def().parallel;
    exchange_ = std::make_unique<Exchange>(
        comm, sim.params().kernel.h, ExchangeOptions{p.rebalance_imbalance, p.rebalance_interval});
    sim.set_exchange(&exchange_->halo);
}

SplitWorld::~SplitWorld() {
    world_.simulation().set_exchange(nullptr);
}

int SplitWorld::rank() const {
    int rank = 0;
    MPI_Comm_rank(exchange_->comm, &rank);
    return rank;
}

int SplitWorld::processes() const {
    int size = 1;
    MPI_Comm_size(exchange_->comm, &size);
    return size;
}

long SplitWorld::total_particles() const {
    return long(exchange_->halo.sum_over_parts(double(world_.simulation().owned_particles())));
}

SplitStatistics SplitWorld::stats() const {
    const ExchangeStatistics& e = exchange_->halo.stats();
    return {long(world_.simulation().owned_particles()), e.ghosts, e.migrated, e.rebalances,
            e.bytes_sent};
}

}  // namespace buoy
