#pragma once
// SIMD (Highway, dynamic dispatch) versions of the DFSPH neighbour passes of
// sph/dfsph_stages.cpp; each writes what its scalar twin writes (to float rounding).
#include "sph/dfsph_stages.hpp"
#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/pair_gradients.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

// The step's pairs (the same pairs, in the same order, as the scalar gathering), the density
// and neighbour count of every particle (as compute_density) and
// alpha[i] = 1 / (|sum m grad W + sum psi grad W|^2 + sum |m grad W|^2), 0 alone.
void simd_gather_pairs(const NeighbourSets& sets, const FluidParams& params, bool wall_pairs,
                       FluidState& fluid, PairGradients& pairs, float* alpha);
// The pressure walls' rows (DfsphState::Walls) for its active walls: pairs, density, alpha.
void simd_gather_wall_pairs(const NeighbourSets& sets, const FluidParams& params,
                            const float* share, const FluidState& fluid, DfsphState::Walls& walls);
// One block of particles [begin, end) each (a caller's own parallel loop, which can then do
// more with the block in the same pass), on the target `simd` names:
// rate[active[a]] = -sum_j m v_j . grad W_bj for the active pressure walls a in [begin, end)
// (pairs by position in active); velocity4: the fluid's velocities as (x, y, z, 0).
void simd_wall_density_rate_block(const SimdChoice& simd, const PairGradients& pairs,
                                  const uint32_t* active, const float* velocity4, float* rate,
                                  size_t begin, size_t end);
// rate[i] = sum_j m (v_i - v_j) . grad W_ij + sum_b psi_b (v_i - v_b) . grad W_ib, velocity4
// as above.
void simd_density_rate_block(const SimdChoice& simd, const PairGradients& pairs,
                             const float* velocity4, float* rate, size_t begin, size_t end);
// v_i -= dt [sum_j m (kappa_i + kappa_j) grad W_ij + sum_b psi_b (kappa_i + kappa_b) grad W_ib],
// kappa_b from kappa_wall for the pairs' walls (PairGradients::split).
void simd_pressure_impulses_block(const SimdChoice& simd, const PairGradients& pairs, float dt,
                                  const float* kappa, const float* kappa_wall, FluidState& fluid,
                                  size_t begin, size_t end);

// a_i = the fluid pairs' viscosity and artificial viscosity (the fluid-fluid share of the
// WCSPH force pass with every pressure zero, surface tension left out: the pairs do not hold
// the colour field); position4: (x, y, z, rho) per particle, velocity4 as above.
void simd_viscous_accelerations(const PairGradients& pairs, const float* position4,
                                const float* velocity4, const FluidParams& params,
                                FluidState& fluid);

}  // namespace buoy
