#pragma once
// A body's draft as a floating body's is measured: the free surface beside it minus its
// lowest point (for summaries and the public API; Archimedes' value is floating_draft).
#include <cstddef>

#include "sim/simulation.hpp"

namespace buoy {

// The free surface at the tank's corner farthest from the body (inset by 1.5 spacings),
// minus the body's lowest point (of the sphere, or of its surface's vertices). Refreshes the
// world (a re-sort) as surface_height_at does.
double body_draft(Simulation& world, size_t body);

}  // namespace buoy
