#pragma once
#include "scene/world_def.hpp"
#include "sph/fluid_params.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

// WCSPH time step. Fixed, or the smallest of (Monaghan 1992; Becker & Teschner 2007 sec. 4):
//   CFL:       cfl * s / (c + v_max)
//   forces:    0.25 sqrt(s / a_max)
//   viscosity: 0.125 s^2 rho0 / mu
// and the maximum; s is the particle spacing.
float choose_time_step(const SolverDef& solver, const FluidParams& params,
                       const MotionStats& motion);

// The longest step the scene's constants alone allow (the fluid at rest, gravity its only
// acceleration), and the scene key whose value sets it: what a run's steps can be at best.
struct StaticTimeStepBound {
    float dt = 0.0f;
    const char* key = "";   // e.g. "solver.speed_of_sound"
    double value = 0.0;     // that key's value, in SI units
    const char* rule = "";  // the criterion, e.g. "cfl s / c"
};
StaticTimeStepBound static_time_step_bound(const SolverDef& solver, const FluidParams& params);

}  // namespace buoy
