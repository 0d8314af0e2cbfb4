#pragma once
// The scene's probes read off a cell-sorted fluid state with fresh density and pressure: a
// world's own (Simulation::probe_values) or the whole fluid of a run split over processes,
// gathered in the same order (parallel runs, docs/parallel.md).
#include <vector>

#include "buoy/scene.hpp"
#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/grid.hpp"

namespace buoy {

// The values of def.probes, in their order.
std::vector<double> read_probes(const WorldDef& def, const FluidParams& params,
                                const GridGeometry& grid, const CellRanges& cells,
                                const FluidState& fluid);

// The free surface's height above (x, z), read as `mode` says (ProbeDef::height_mode).
double read_surface_height(const WorldDef& def, const FluidParams& params, const GridGeometry& grid,
                           const CellRanges& cells, const FluidState& fluid, float x, float z,
                           HeightMode mode);

}  // namespace buoy
