#include "sph/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

namespace buoy {
namespace {

// Calls bound(dt, key, value, rule) for each criterion of the adaptive step that applies,
// with the scene key that sets it when the fluid is at rest (the CFL bound then rests on the
// speed of sound alone, the force bound on gravity alone).
template <class Bound>
void for_each_bound(const SolverDef& solver, const FluidParams& params, const MotionStats& motion,
                    Bound&& bound) {
    const float s = params.spacing;
    // WCSPH: sound crosses a particle spacing in a fraction of the step (the CFL condition
    // on c + |v|). DFSPH has no sound speed: only the flow itself must not cross a spacing
    // (Bender & Koschier 2017, sec. 5).
    const float signal =
        solver.is_dfsph() ? motion.max_speed : params.speed_of_sound + motion.max_speed;
    // A scene without the key gets 10 x its expected top speed (sim/simulation.cpp), which gravity,
    // the blocks' heights and the nozzles' speeds set: the message must not blame a key the
    // scene does not have.
    const char* sound_key =
        solver.speed_of_sound
            ? "solver.speed_of_sound"
            : "solver.speed_of_sound (not set; 10 x the scene's expected top speed)";
    if (signal > 0.0f)
        bound(solver.cfl * s / signal, sound_key, params.speed_of_sound, "cfl s / c");
    if (motion.max_acceleration > 0.0f)
        bound(0.25f * std::sqrt(s / motion.max_acceleration), "solver.gravity",
              motion.max_acceleration, "0.25 sqrt(s / |g|)");
    if (params.viscosity > 0.0f)
        bound(0.125f * s * s * params.rest_density / params.viscosity, "solver.viscosity",
              params.viscosity, "0.125 s^2 rho0 / mu");
}

}  // namespace

float choose_time_step(const SolverDef& solver, const FluidParams& params,
                       const MotionStats& motion) {
    if (solver.time_step_mode == TimeStepMode::Fixed) return solver.time_step_fixed;
    float dt = solver.time_step_max;
    for_each_bound(solver, params, motion, [&](float bound, const char*, double, const char*) {
        dt = std::min(dt, bound);
    });
    return dt;
}

StaticTimeStepBound static_time_step_bound(const SolverDef& solver, const FluidParams& params) {
    if (solver.time_step_mode == TimeStepMode::Fixed)
        return {solver.time_step_fixed, "solver.time_step.fixed", solver.time_step_fixed,
                "the fixed step"};
    StaticTimeStepBound b{solver.time_step_max, "solver.time_step.max", solver.time_step_max,
                          "the largest step"};
    // At rest: no speed, gravity the only acceleration.
    MotionStats rest;
    rest.max_speed = 0.0f;
    // In double: 1e38 m/s^2 squared is inf in float.
    rest.max_acceleration = float(glm::length(glm::dvec3(params.gravity)));
    for_each_bound(solver, params, rest,
                   [&](float dt, const char* key, double value, const char* rule) {
                       if (dt < b.dt) b = {dt, key, value, rule};
                   });
    return b;
}

std::string tiny_time_step_warning(const SolverDef& solver, const FluidParams& params) {
    constexpr float kTinyStep = 1e-6f;  // a million steps per simulated second
    const StaticTimeStepBound b = static_time_step_bound(solver, params);
    if (b.dt >= kTinyStep) return "";
    char text[256];
    std::snprintf(text, sizeof text,
                  "%s = %g limits the time step to %.3g s (%s): each simulated second takes "
                  "%.3g steps",
                  b.key, b.value, double(b.dt), b.rule, 1.0 / double(b.dt));
    return text;
}

}  // namespace buoy
