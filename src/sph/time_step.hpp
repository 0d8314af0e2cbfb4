#pragma once
#include <string>

#include "buoy/scene.hpp"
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

// A scene whose constants force steps under a microsecond runs for a very long time (a speed
// of sound of 4e9 m/s: steps of 1e-12 s). It may be meant, so it is a warning, not an error:
// the key and value that set the step, e.g. "solver.speed_of_sound = 4.3e+09 limits the time
// step to 1.86e-12 s (cfl s / c): each simulated second takes 5.37e+11 steps"; "" otherwise.
std::string tiny_time_step_warning(const SolverDef& solver, const FluidParams& params);

}  // namespace buoy
