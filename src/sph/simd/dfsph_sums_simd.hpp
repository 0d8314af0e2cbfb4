#pragma once
// SIMD (Highway, dynamic dispatch) versions of the DFSPH neighbour passes of
// sph/dfsph_stages.cpp; each writes exactly what its scalar twin writes.
#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

// alpha[i] = 1 / (|sum m grad W + sum psi grad W|^2 + sum |m grad W|^2), 0 alone.
void simd_dfsph_factor(const NeighbourSets& sets, const FluidParams& params,
                       const FluidState& fluid, float* alpha);
// rate[i] = sum_j m (v_i - v_j) . grad W_ij + sum_b psi_b (v_i - v_b) . grad W_ib.
void simd_density_rate(const NeighbourSets& sets, const FluidParams& params,
                       const FluidState& fluid, float* rate);
// v_i -= dt [sum_j m (kappa_i + kappa_j) grad W_ij + sum_b psi_b kappa_i grad W_ib].
void simd_pressure_impulses(const NeighbourSets& sets, const FluidParams& params, float dt,
                            const float* kappa, FluidState& fluid);

}  // namespace buoy
