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
// and grid need more than `budget` bytes, or more than 2e9 particles or cells.
void check_scene_size(const WorldDef& def, const GridGeometry& grid, int layers, double budget);

// Refuses scenes whose kernel constants or particle mass are not finite and non-zero in
// float.
void check_float_range(const WorldDef& def, const FluidParams& params);

// The machine's physical memory: the budget of a world given none.
double physical_memory_bytes();

}  // namespace buoy
