#include "sph/time_step.hpp"

#include <algorithm>
#include <cmath>

namespace buoy {

float choose_time_step(const SolverDef& solver, const FluidParams& params,
                       const MotionStats& motion) {
    if (solver.time_step_mode == TimeStepMode::Fixed) return solver.time_step_fixed;
    const float s = params.spacing;
    float dt = solver.time_step_max;
    // WCSPH: sound crosses a particle spacing in a fraction of the step (the CFL condition
    // on c + |v|). DFSPH has no sound speed: only the flow itself must not cross a spacing
    // (Bender & Koschier 2017, sec. 5).
    const float signal =
        solver.is_dfsph() ? motion.max_speed : params.speed_of_sound + motion.max_speed;
    if (signal > 0.0f) dt = std::min(dt, solver.cfl * s / signal);
    if (motion.max_acceleration > 0.0f)
        dt = std::min(dt, 0.25f * std::sqrt(s / motion.max_acceleration));
    if (params.viscosity > 0.0f)
        dt = std::min(dt, 0.125f * s * s * params.rest_density / params.viscosity);
    return dt;
}

StaticTimeStepBound static_time_step_bound(const SolverDef& solver, const FluidParams& params) {
    if (solver.time_step_mode == TimeStepMode::Fixed)
        return {solver.time_step_fixed, "solver.time_step.fixed", solver.time_step_fixed,
                "the fixed step"};
    const float s = params.spacing;
    StaticTimeStepBound b{solver.time_step_max, "solver.time_step.max", solver.time_step_max,
                          "the largest step"};
    auto consider = [&](float dt, const char* key, double value, const char* rule) {
        if (dt < b.dt) b = {dt, key, value, rule};
    };
    if (!solver.is_dfsph() && params.speed_of_sound > 0.0f)
        consider(solver.cfl * s / params.speed_of_sound, "solver.speed_of_sound",
                 params.speed_of_sound, "cfl s / c");
    const float g =
        std::sqrt(params.gravity.x * params.gravity.x + params.gravity.y * params.gravity.y +
                  params.gravity.z * params.gravity.z);
    if (g > 0.0f) consider(0.25f * std::sqrt(s / g), "solver.gravity", g, "0.25 sqrt(s / |g|)");
    if (params.viscosity > 0.0f)
        consider(0.125f * s * s * params.rest_density / params.viscosity, "solver.viscosity",
                 params.viscosity, "0.125 s^2 rho0 / mu");
    return b;
}

}  // namespace buoy
