#pragma once
// Morris & Monaghan 1997's switch for Monaghan's artificial viscosity: each particle carries
// its own alpha, which a compression raises and which otherwise decays,
//   d alpha_i / dt = -(alpha_i - alpha_min) / tau + S_i,    tau = h_s / (l c0),
//   S_i = max(-(div u)_i, 0) (alpha_max - alpha_i)
// (Morris & Monaghan 1997, sec. 3; the factor (alpha_max - alpha_i), which bounds alpha, is
// Rosswog et al. 2000's), with h_s = h / 2 the smoothing length and l the decay constant. The
// divergence is SPH's, (div u)_i = -(1/rho_i) sum_j m u_ij . grad W_ij (+ the walls' and
// bodies' terms), that is -(d rho_i/dt) / rho_i: the rate the density pass gives
// (ContinuityRate in sph/wcsph_stages.hpp), at the positions and velocities the step ended
// with. A pair feels alpha_ij = (alpha_i + alpha_j) / 2.
//
// Why: no constant alpha both damps a dam break's impact and spares a sloshing wave's period
// (docs/validation.md, "Artificial viscosity", has the figures, the switch's among them).
#include <algorithm>
#include <cstddef>

#include "sph/fluid_params.hpp"

namespace buoy {

// alpha over a step of dt, implicit Euler in alpha (the law is linear in it), from the density
// rate and density of each particle: it stays within [alpha_min, alpha_max] for any dt.
void advance_viscosity_switch(const FluidParams& params, float dt, const float* density_rate,
                              const float* density, float* alpha, size_t n);

// One particle's step of the same.
inline float advanced_switch_alpha(const FluidParams& params, float dt, float density_rate,
                                   float density, float alpha) {
    const float inv_tau = params.switch_decay * params.speed_of_sound / (0.5f * params.kernel.h);
    const float compression = density_rate > 0.0f ? density_rate / density : 0.0f;  // -div u
    const float next =
        (alpha + dt * (params.switch_alpha_min * inv_tau + compression * params.switch_alpha_max)) /
        (1.0f + dt * (inv_tau + compression));
    // (Within the bounds in exact arithmetic; the clamp takes float's rounding past them.)
    return std::clamp(next, params.switch_alpha_min, params.switch_alpha_max);
}

}  // namespace buoy
