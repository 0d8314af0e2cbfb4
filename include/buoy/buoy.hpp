#pragma once
// Buoy: SPH fluid simulation with two-way rigid-body coupling, as a library. Link Buoy::core
// for the scene and the World, Buoy::io for the output files too (find_package(Buoy) or
// pkg-config buoy).
//   buoy/scene.hpp   the scene: load_scene, parse_scene, or a WorldDef built in code
//   buoy/world.hpp   World: step, advance_to, the particle arrays, bodies, probes, controls
//   buoy/output.hpp  VTK frames and series, the probes' and bodies' CSVs, checkpoints
//   buoy/errors.hpp  SceneError (bad input), SimulationError (the run diverged)
#include "buoy/errors.hpp"
#include "buoy/output.hpp"
#include "buoy/scene.hpp"
#include "buoy/version.hpp"
#include "buoy/world.hpp"
