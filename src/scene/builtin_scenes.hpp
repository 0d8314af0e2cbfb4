#pragma once
// Scenes compiled into the program, for `buoy bench` and the microbenchmarks.
#include <optional>
#include <string>

#include "buoy/scene.hpp"

namespace buoy {

// builtin_scene_json and builtin_scene_names are public (buoy/scene.hpp).

// Rescales the particle spacing so that the fluid blocks hold about `particles` particles
// (the same shape at another resolution); a fixed time step scales with the spacing.
void rescale_to_particles(WorldDef& def, long particles);

// Switches the scene to another solver method (`buoy bench --method`); nothing when it uses
// that one already. A switch to DFSPH also switches to CFL steps of up to at least 5 ms: the
// large step is DFSPH's point.
void switch_solver_method(WorldDef& def, const std::string& method);

}  // namespace buoy
