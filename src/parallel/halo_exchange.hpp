#pragma once
// The FluidExchange of a world split over MPI processes (sim/fluid_exchange.hpp): each step,
// particles whose cells another process owns migrate there, and each process receives the
// ghosts within two support radii of its region, in one all-to-all exchange; the regions are
// rebalanced (CellPartition) when the most loaded process holds more than a set factor of the
// mean.
#include <cstdint>
#include <vector>

#include "base/padded_vector.hpp"
#include "parallel/cell_partition.hpp"
#include "parallel/mpi_processes.hpp"
#include "sim/fluid_exchange.hpp"

namespace buoy {

struct ExchangeOptions {
    // Rebalance when the most particles on one process exceed the mean by this factor...
    double rebalance_imbalance = 1.1;
    // ...checked every this many exchanges (one per step).
    long rebalance_interval = 20;
};

struct ExchangeStatistics {
    long exchanges = 0;
    long rebalances = 0;  // after the first partition
    long migrated = 0;    // particles this process handed to another, summed over exchanges
    long ghosts = 0;      // ghosts received at the last exchange
    long ghosts_total = 0;
    double bytes_sent = 0.0;       // to other processes, summed over exchanges
    double seconds_waiting = 0.0;  // in MPI's calls
};

class HaloExchange final : public FluidExchange {
  public:
    HaloExchange(const MpiProcesses& processes, float support_radius,
                 const ExchangeOptions& options = {});
    // Over the processes of `comm` (MPI started by the caller).
    HaloExchange(MPI_Comm comm, float support_radius, const ExchangeOptions& options = {});

    void exchange(const GridGeometry& grid, FluidState& fluid,
                  const std::vector<uint32_t>& last_cells, std::vector<uint8_t>& ghost,
                  const std::vector<ParticleFloats*>& carried, const Staging& staging) override;
    void plan_ghost_updates(const GridGeometry& grid, const FluidState& fluid,
                            const std::vector<uint8_t>& ghost) override;
    void update_ghosts(std::initializer_list<float*> arrays) override;
    double max_over_parts(double value) override;
    bool all_parts(bool value) override;
    double sum_over_parts(double value) override;
    void sum_over_parts(ParticleFloats& values) override;
    void gather_all(const std::vector<double>& mine, std::vector<double>& all) override;
    bool owns(const GridGeometry& grid, float x, float y, float z) const override;
    long regions_version() const override { return first_ ? 0 : 1 + stats_.rebalances; }
    void begin_from_parts() override { from_parts_ = first_; }
    void held_box(const GridGeometry& grid, glm::dvec3& lo, glm::dvec3& hi) const override;

    double bytes_held() const override;
    const ExchangeStatistics& stats() const { return stats_; }
    const CellPartition& partition() const { return partition_; }

  private:
    // One particle on the wire: what a step carries, and in one word the cell it was last
    // sorted into (a grid has fewer than 2^31 cells: the scene's limits) and whether it comes
    // as a ghost (the top bit).
    struct Record {
        float x, y, z, vx, vy, vz;
        uint32_t id, cell_and_ghost;
        static constexpr uint32_t kGhostBit = 0x80000000u;
        static constexpr uint32_t kNotSortedOnWire = 0x7FFFFFFFu;  // for kNotSorted
        static uint32_t pack(uint32_t last_cell, bool ghost) {
            return (last_cell == kNotSorted ? kNotSortedOnWire : last_cell) |
                   (ghost ? kGhostBit : 0u);
        }
        uint32_t last_cell() const {
            const uint32_t cell = cell_and_ghost & ~kGhostBit;
            return cell == kNotSortedOnWire ? kNotSorted : cell;
        }
        bool ghost() const { return (cell_and_ghost & kGhostBit) != 0; }
    };  // followed on the wire by one float of each carried array that travels (stride_)
    void balance(const GridGeometry& grid, const FluidState& fluid, bool whole_world);
    // How far from its region a process takes ghosts, per axis.
    static glm::dvec3 ghost_reach(const GridGeometry& grid);
    bool needs_rebalance(size_t owned);

    MPI_Comm comm_;
    int rank_ = 0, size_ = 1;
    float support_radius_;
    ExchangeOptions options_;
    CellPartition partition_;
    ExchangeStatistics stats_;
    bool first_ = true;
    bool from_parts_ = false;  // begin_from_parts() before the first exchange
    long since_check_ = 0;
    // A run of particles in cells that go to the same other parts: [begin, end) of this
    // process's arrays, to the parts send_run_parts_[first_part, first_part + parts) (the
    // cell's owner first, as CellPartition::destinations gives them; this process among them
    // where it keeps the run too).
    struct SendRun {
        uint32_t begin, end, first_part, parts;
    };
    // One thread's share of the runs, and its scratch.
    struct ThreadRuns {
        std::vector<SendRun> runs;
        std::vector<int> parts, destinations;
    };
    void classify(const GridGeometry& grid, const FluidState& fluid, glm::dvec3 reach, bool first,
                  size_t begin, size_t end, std::vector<uint8_t>& keep, ThreadRuns& out) const;
    // Kept between steps: no allocation once warm.
    std::vector<SendRun> send_runs_;
    std::vector<int> send_run_parts_;
    std::vector<size_t> run_part_offsets_;  // each run's first byte in each part's records
    std::vector<ThreadRuns> thread_runs_;
    std::vector<unsigned char> send_, incoming_;  // records of stride_ bytes
    size_t stride_ = sizeof(Record);
    ParticleFloats staged_carried_[kMaxCarried];  // likewise, the carried arrays
    std::vector<ParticleFloats*> travels_;        // the carried arrays that travel
    std::vector<double> sum_terms_;
    std::vector<int> destinations_;     // of the cell at hand
    std::vector<size_t> heads_, ends_;  // of each sender's records in incoming_
    std::vector<int> send_bytes_, receive_bytes_, send_offsets_, receive_offsets_;
    // plan_ghost_updates's: the owned particles each process holds as ghosts, and the ghosts
    // here that each process owns, in the sorted order (the same relative order on both
    // sides: a cell's particles are in the order a single process gives them everywhere).
    std::vector<std::vector<uint32_t>> ghosts_sent_, ghosts_received_;
    ParticleFloats update_send_, update_receive_;
    std::vector<int> update_send_counts_, update_receive_counts_, update_send_offsets_,
        update_receive_offsets_;
};

}  // namespace buoy
