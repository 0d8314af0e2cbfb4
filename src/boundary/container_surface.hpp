#pragma once
// The container's walls and the obstacles as triangles, for output (ParaView shows the tank
// beside the particles).
#include "boundary/triangle_mesh.hpp"
#include "buoy/scene.hpp"

namespace buoy {

// The container's faces (no lid when it has an open top) labelled 0, and obstacle k's
// faces labelled k + 1; in the tank's frame, at rest.
TriangleMesh container_surface(const ContainerDef& container,
                               const std::vector<ObstacleDef>& obstacles);

}  // namespace buoy
