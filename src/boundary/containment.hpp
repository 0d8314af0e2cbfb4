#pragma once
// Safety net behind the boundary particles: a particle that a violent impact pushes past a
// wall or into an obstacle is put back on the surface (a small margin inside) and loses the
// velocity component into it. With boundary particles of the right volume this almost never
// triggers, but it guarantees that nothing leaks out of the container.
#include <vector>

#include "buoy/scene.hpp"
#include "sph/fluid_state.hpp"

namespace buoy {

// Returns how many particles were corrected.
long keep_inside(const ContainerDef& container, const std::vector<ObstacleDef>& obstacles,
                 float margin, FluidState& fluid);

}  // namespace buoy
