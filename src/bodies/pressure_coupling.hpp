#pragma once
// Pressure coupling (Akinci et al. 2012, sec. 4.2, eqs. 10-13): the force the fluid exerts on
// each boundary particle of a body is the opposite of the pressure and viscous force that
// particle exerts on the fluid in compute_accelerations, term by term, so momentum is
// exchanged, not made.
#include <vector>

#include "base/padded_vector.hpp"
#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

// f_b = sum_i m (psi_b (p_i/rho_i^2 + p_b/rho_b^2) grad W_ib ... ) with the sign that makes
// f_b = -(force on i from b), summed over the fluid neighbours i of every body particle b.
void body_particle_forces(const NeighbourSets& sets, const FluidParams& params,
                          const FluidState& fluid, ParticleFloats& fx, ParticleFloats& fy,
                          ParticleFloats& fz);

}  // namespace buoy
