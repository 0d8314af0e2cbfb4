#pragma once
// The bodies' triangle surfaces at their current poses, for output (ParaView) and drawing.
#include <cstdint>

#include "bodies/rigid_bodies.hpp"
#include "bodies/rigid_world.hpp"
#include "boundary/triangle_mesh.hpp"
#include "buoy/scene.hpp"

namespace buoy {

// Appends the surface of body `shape` at pose `state`, its triangles labelled `body`.
void append_body_surface(TriangleMesh& mesh, const BodyDef& shape, const BodyState& state,
                         int32_t body);
// Every body's surface at its present pose, body k's triangles labelled k.
TriangleMesh body_surfaces(const RigidBodies& bodies);

}  // namespace buoy
