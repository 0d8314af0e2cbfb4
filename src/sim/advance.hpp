#pragma once
// Stepping a world to a given time, as `buoy run` reaches each frame and the public World's
// advance_to does: the last step is cut to end on the time.
#include "sim/simulation.hpp"

namespace buoy {

// A remainder below this [s] is float rounding of the steps' sum, not a step to take.
constexpr double kTimeEpsilon = 1e-9;

// Steps `world` until time t; after_step() after each step, and a false from it stops there.
// Returns whether t was reached.
template <class AfterStep>
bool advance_to(Simulation& world, double t, AfterStep&& after_step) {
    while (world.time() < t - kTimeEpsilon) {
        world.step(t - world.time());
        if (!after_step()) return world.time() >= t - kTimeEpsilon;
    }
    return true;
}

}  // namespace buoy
