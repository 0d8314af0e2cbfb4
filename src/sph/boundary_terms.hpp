#pragma once
// The pressure and viscous terms between a fluid particle i and a boundary particle b (of a
// wall or of a rigid body), written once: the fluid's force loop and the bodies' reaction
// (pressure coupling) both call them, so the two forces are exact opposites.
#include "sph/kernels.hpp"

namespace buoy {

// a_i += f (x_i - x_b) with f = -psi_b (p_i/rho_i^2 + p_b/rho_b^2) |grad W| / r
// (the symmetric pressure term with the boundary's own density and pressure; Akinci et al.
// 2012, eq. 10, with Crespo et al. 2007's boundary pressure).
template <class Kernels>
inline float boundary_pressure_factor(const KernelConstants& k, float r, float psi_b,
                                      float pi_over_rho2, float pb_over_rho2) {
    return -psi_b * (pi_over_rho2 + pb_over_rho2) * Kernels::grad_over_r(k, r);
}

// a_i -= g (u_i - u_b) with g = psi_b mu / (rho_i rho0) lap W (Akinci et al. 2012, eq. 11,
// with the viscosity Laplacian of Müller et al. 2003, eq. 22).
inline float boundary_viscous_factor(const KernelConstants& k, float r, float psi_b, float mu,
                                     float rho_i, float rho0) {
    return psi_b * mu / (rho_i * rho0) * k.visc_lap * (k.h - r);
}

}  // namespace buoy
