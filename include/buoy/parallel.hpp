#pragma once
// Buoy::parallel: one scene's World split over MPI processes (docs/parallel.md), for a
// program that starts MPI itself. Every process of the communicator builds a World from the
// same scene and splits it before its first step; from then on each process steps the part of
// the fluid in its own region of the grid, and together they take the steps one process
// takes alone (on the scalar path, `WorldOptions::simd = "scalar"`, bit for bit):
//
//   MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
//   buoy::World world(buoy::load_scene("scene.json"), {.threads = 1});
//   {
//       buoy::SplitWorld split(world, MPI_COMM_WORLD);
//       world.advance_to(1.0);             // every process, the same calls
//       long n = split.total_particles();  // every process, at the same point
//   }
//   MPI_Finalize();
//
// A process need not make the whole world first: made with WorldOptions::part = its rank and
// parts = the processes, a World holds only that process's share of the fluid, and the split
// sends each particle to its region at the first step (examples/embed_split).
//
// Calls that step or refresh the world are collective: every process makes them in the same
// order (World::bodies() too, which refreshes to measure the drafts). Between steps the world's
// arrays hold this process's own particles (refresh() adds the ghosts it reads from its neighbours'
// regions until the next step); its bodies, probes and statistics are this process's view, except
// where the statistics say otherwise. The regions are rebalanced by the scene's `parallel` keys.
#include <memory>

#include <mpi.h>

#include "buoy/world.hpp"

namespace buoy {

// What the exchange between the processes did, on this process.
struct SplitStatistics {
    long owned_particles = 0;  // as of the last step
    long ghosts = 0;           // copies of other processes' particles at the last exchange
    long migrated = 0;         // particles handed to another process, over all exchanges
    long rebalances = 0;       // new regions after the first
    double bytes_sent = 0.0;   // to other processes, over all exchanges
};

class SplitWorld {
  public:
    // Throws SceneError (on every process alike) for what a split run does not do.
    SplitWorld(World& world, MPI_Comm comm);
    // The world keeps this process's part and must not step again.
    ~SplitWorld();
    SplitWorld(const SplitWorld&) = delete;
    SplitWorld& operator=(const SplitWorld&) = delete;

    World& world() { return world_; }
    int rank() const;
    int processes() const;
    // The fluid's particles on all processes together (collective).
    long total_particles() const;
    SplitStatistics stats() const;

  private:
    struct Exchange;
    World& world_;
    std::unique_ptr<Exchange> exchange_;
};

}  // namespace buoy
