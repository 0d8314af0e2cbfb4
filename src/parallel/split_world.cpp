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
