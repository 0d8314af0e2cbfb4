#pragma once
// Point measurements on the current fluid state (fluid sorted, density and pressure fresh).
#include <glm/vec3.hpp>

#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"
#include "sph/grid.hpp"

namespace buoy {

// Shepard colour field c(x) = sum_j (m / rho_j) W(x - x_j): about 1 inside the fluid, 0
// outside, about 0.5 on the free surface.
float colour_field(const GridGeometry& grid, const CellRanges& cells, const FluidState& fluid,
                   const KernelConstants& kernel, float px, float py, float pz);

// SPH pressure at a point, normalised by the colour field (Shepard) so that it is not
// biased low next to a wall; 0 where the colour field is below 0.05 (no fluid near).
float interpolate_pressure(const GridGeometry& grid, const CellRanges& cells,
                           const FluidState& fluid, const KernelConstants& kernel, float px,
                           float py, float pz);

// The pressure averaged over a round sensor face of `diameter` centred at `centre`, in the
// plane normal to `normal` (unit): interpolate_pressure at points spread evenly over the
// face (a sunflower pattern, Vogel 1979), about four per spacing squared, at least 7 and at
// most 256. Dry points read 0, as the atmosphere does on a gauge.
float face_pressure(const GridGeometry& grid, const CellRanges& cells, const FluidState& fluid,
                    const KernelConstants& kernel, glm::vec3 centre, glm::vec3 normal,
                    float diameter, float spacing);

// Free-surface height above `floor_y` at (x, z): the highest y where the colour field
// reaches 0.5, found by a downward scan from `top_y` and bisection. 0 where there is no fluid.
// Isolated droplets (c < 0.5 everywhere) do not count; spray and a sheet thrown over the
// point do.
float surface_height(const GridGeometry& grid, const CellRanges& cells, const FluidState& fluid,
                     const KernelConstants& kernel, float x, float z, float floor_y, float top_y,
                     float spacing);

// Height above `floor_y` of the water column standing on the solid at `ground_y` (the floor,
// or an obstacle's top) under (x, z), as a wave gauge in the water reads it: wet when the
// colour field reaches 0.5 within two spacings above the ground, then scanned up until it
// falls below 0.5, and bisected. 0 when dry at the ground; what flies above the column's top
// does not count.
float column_height(const GridGeometry& grid, const CellRanges& cells, const FluidState& fluid,
                    const KernelConstants& kernel, float x, float z, float floor_y, float ground_y,
                    float top_y, float spacing);

}  // namespace buoy
