#pragma once
// The equation of state over a range of particles, on the calling thread: what
// compute_pressure does in parallel, and what the SIMD density passes apply to each block of
// particles whose density they have just finished (so the pressures are written where the
// densities are, without a pass of their own).
#include <cstddef>

#include "sph/fluid_params.hpp"

namespace buoy {

// pressure[i] for i in [begin, end) from density[i], negative pressures clamped to zero (no
// tensile instability at the free surface). Tait: p = B ((rho/rho0)^gamma - 1) (Becker &
// Teschner 2007, eq. 6); linear: p = k (rho - rho0).
void pressures_from_densities(const FluidParams& params, const float* density, float* pressure,
                              size_t begin, size_t end);

}  // namespace buoy
