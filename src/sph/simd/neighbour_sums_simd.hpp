#pragma once
// SIMD (Google Highway, dynamic dispatch) versions of the neighbour sums of wcsph_stages.cpp:
// the same formulas, many candidate neighbours per instruction over the contiguous, cell-
// sorted particle runs. Each writes exactly what its scalar twin writes.
#include <cstdint>

#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

// fluid.density and fluid.neighbours (as sum_density in wcsph_stages.cpp); with walls (the
// sets' boundary) also walls->density, as sum_boundary_density gives it with wall_share, and
// with walls and bodies (the bodies' particles) also bodies->density, as sum_boundary_density
// gives it without.
// With `pressures`, also the pressures (pressures_from_densities) of the fluid, of the walls
// and, where they are summed, of the bodies' particles; with `stats`, density_stats's result,
// each block tallied as its densities are finished.
void simd_sum_density(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                      BoundaryParticles* walls = nullptr, const float* wall_share = nullptr,
                      BoundaryParticles* bodies = nullptr, bool pressures = false,
                      DensityStats* stats = nullptr);
// fluid.ax, ay, az (as accelerate); with `motion`, also measure_motion's result, each block
// measured as its accelerations are finished; with `onto_bodies` and pressure, also the
// fluid's force on each body particle (compute_accelerations).
void simd_accelerate(const NeighbourSets& sets, const FluidParams& params, FluidState& fluid,
                     bool pressure = true, MotionStats* motion = nullptr,
                     BodyParticleForces* onto_bodies = nullptr);
// simd_accelerate's second half, without surface tension: fluid.ax, ay, az hold the fluid
// pairs' share (summed elsewhere) and get the walls', the bodies' and gravity added.
void simd_add_boundary_forces_and_gravity(const NeighbourSets& sets, const FluidParams& params,
                                          FluidState& fluid, bool pressure);

// HWY_TARGET of the code the calls above run with the choice `simd` (for the tests: a
// world's choice is the code that runs).
int64_t simd_dispatched_target(const SimdChoice& simd);

}  // namespace buoy
