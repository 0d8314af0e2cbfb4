#pragma once
// The checks a scene passes before a world allocates anything for it: that its particles and
// grid fit the memory budget and 32-bit indices, and that its constants are finite in float.
// Each refusal is a SceneError naming the key and its value.
#include "buoy/scene.hpp"
#include "sph/fluid_params.hpp"
#include "sph/grid.hpp"

namespace buoy {

// Lattice points in a block at spacing s (in double: a tiny spacing must give a count that
// check_scene_size refuses, not an integer overflow).
double lattice_count(const Aabb& box, float s);

// The fluid particles a scene can come to hold: its blocks' lattice points and its nozzles'
// budgets (the largest of which is the key to blame when they are most of it).
struct FluidParticleBound {
    double blocks = 0.0;
    double nozzles = 0.0;
    size_t largest_nozzle = 0;
    double total() const { return blocks + nozzles; }
};
FluidParticleBound fluid_particle_bound(const WorldDef& def);

// Refuses scenes whose particles (fluid blocks, nozzles' budgets, walls with `layers` layers)
// and grid need more than `budget` bytes, or more than 2e9 particles or cells. A world split
// over `parts` processes (ExecutionOptions::parts) weighs one part's share against its budget:
// the fluid divided among the parts, with a halo and the rebalancing's slack (split_share),
// and the first exchange's records; the grid's cells, the walls, the bodies and the probes
// whole (a part starts on the whole grid, samples all the walls at a new partition, and
// holds every body and probe).
void check_scene_size(const WorldDef& def, const GridGeometry& grid, int layers, double budget,
                      size_t parts = 1);

// The share of the whole fluid one of `parts` regions holds, ghosts and imbalance included,
// for `particles` in all: 1.1 / parts (the rebalancing's bound) times (1 + w / n^(1/3))^f, a
// cube of n = particles / parts spacings with a halo w = 4.8 spacings deep on each of the f =
// ceil(log2 parts) faces (at most 6) that recursive bisection cuts (docs/parallel.md, "A cost
// model"); at most the whole.
double split_share(double particles, size_t parts);

// Refuses scenes whose kernel constants or particle mass are not finite and non-zero in
// float.
void check_float_range(const WorldDef& def, const FluidParams& params);

// The machine's physical memory: the budget of a world given none.
double physical_memory_bytes();

}  // namespace buoy
