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

}  // namespace buoy
